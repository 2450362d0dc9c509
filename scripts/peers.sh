#!/usr/bin/env bash
# The peer comparison in one sitting: CasADi's generated C (../shared/casadi-bench), Pinocchio
# (../shared/pinocchio-bench) and our generated functions (generated-examples/benches/peers.rs,
# built with -C target-cpu=native as the peers are with -march=native), on the rigid PUMA 560
# of ../shared/pinocchio-bench/models/puma560.txt. Prints one markdown table of ns/call
# (medians) with the ratios, then the operation counts beside CasADi's instruction counts.
#   scripts/peers.sh            (from the repository root; needs python3 with venv, gcc, g++)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
shared=${DYNGEN_SHARED:-$root/../shared}
model=$shared/pinocchio-bench/models/puma560.txt
out=$(mktemp -d)
bash "$shared/casadi-bench/run.sh" "$model" > "$out/casadi.txt"
bash "$shared/pinocchio-bench/run.sh" "$model" > "$out/pinocchio.txt"
(cd "$root" && RUSTFLAGS="-C target-cpu=native" CARGO_TARGET_DIR="$root/target/native" \
  cargo bench -q -p generated-examples --features bench --bench peers -- --warm-up-time 1 --measurement-time 3 \
  --output-format bencher) > "$out/dyngen.txt"
(cd "$root" && cargo run -q --release -p dyngen --example deriv_ops -- \
  generated-examples/benches/puma560_rigid.yaml) > "$out/ops.txt"
# name -> median ns
med() { awk -v f="$2" '$1 == f { for (i = 2; i <= NF; i++) if ($i == "median") { print $(i + 1); exit } }' "$1"; }
pin() { # the fastest variant of a Pinocchio algorithm
  awk -v f="$1" 'index($1, f) == 1 && ($1 == f || substr($1, length(f) + 1, 1) == "(") {
    for (i = 2; i <= NF; i++) if ($i == "median") { v = $(i + 1); if (best == "" || v + 0 < best + 0) best = v } }
    END { print best }' "$out/pinocchio.txt"; }
ours() { awk -v f="puma560_rigid/$1" '$2 == f { gsub(",", "", $5); print $5 }' "$out/dyngen.txt"; }
ops() { awk -v f="$1" '$1 == f { print $2 }' "$out/ops.txt"; }
echo "| function | dyngen | CasADi C | Pinocchio | CasADi / dyngen | Pinocchio / dyngen |"
echo "|---|---|---|---|---|---|"
for pair in inverse_dynamics:rnea inertia:crba coriolis:computeCoriolisMatrix \
  gravity:computeGeneralizedGravity forward_dynamics:aba \
  inverse_dynamics_derivatives:computeRNEADerivatives inertia_inverse:computeMinverse \
  forward_dynamics_derivatives:computeABADerivatives; do
  f=${pair%%:*} p=${pair#*:}
  d=$(ours "$f") c=$(med "$out/casadi.txt" "$f") q=$(pin "$p")
  awk -v f="$f" -v d="$d" -v c="$c" -v q="$q" -v p="$p" \
    'BEGIN { printf "| %s | %.0f | %.0f | %.0f (%s) | %.2f× | %.2f× |\n", f, d, c, q, p, c / d, q / d }'
done
echo
echo "Operations (+ − × ÷) of our functions, and CasADi's instruction counts:"
grep "instructions" "$out/casadi.txt" | sed 's/^ *//'
for f in inverse_dynamics inertia coriolis gravity forward_dynamics inverse_dynamics_derivatives \
  inertia_inverse forward_dynamics_derivatives gravity_jacobian; do
  printf '  %-30s %5s ops\n' "$f" "$(ops "$f")"
done
rm -r "$out"
