#!/usr/bin/env bash
# The one-sitting timing table of docs/performance.md ("At the floor"): our generated Rust
# (generated-examples/benches/peers.rs: the rigid PUMA 560, the Panda and the PUMA 560 in f32,
# default settings) built twice — with `-C target-cpu=native` and with no target-cpu (the
# baseline x86-64 ISA) — against CasADi's generated C of the same functions
# (../shared/casadi-bench) compiled with `gcc -O3 -march=native` and with `gcc -O3`, and
# Pinocchio 4 (../shared/pinocchio-bench, -O3 -march=native). ROUNDS interleaved rounds (each
# round runs every side once, one after the other); each cell is the median over the rounds of
# each round's median ns/call. Prints one markdown table per model with the ratios
# CasADi / dyngen at matched flags.
#   scripts/floor.sh [ROUNDS] [NCALLS]      (default 3 rounds, 200000 calls per C run)
# Needs gcc, g++, and a python with casadi and numpy ($CASADI_PYTHON, default
# /work/pinvenv/bin/python, else the venv that ../shared/casadi-bench/run.sh installs);
# about 30 minutes with the builds (Pinocchio's first compile alone takes about 10).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
shared=${DYNGEN_SHARED:-$root/../shared}
rounds=${1:-3}
calls=${2:-200000}
py=${CASADI_PYTHON:-/work/pinvenv/bin/python}
if [ ! -x "$py" ]; then
  bash "$shared/casadi-bench/run.sh" /dev/null > /dev/null 2>&1 || true
  py=${XDG_CACHE_HOME:-$HOME/.cache}/dyngen-casadi/bin/python
fi
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
fns="inverse_dynamics inertia coriolis gravity forward_dynamics inverse_dynamics_derivatives inertia_inverse forward_dynamics_derivatives"
models="puma560_rigid:puma560.txt panda:panda.txt"

# Ours: one bench binary per flag set (criterion), built once.
bench() { # TAG -> runs the peers bench, bencher format
  local dir=$root/target/floor-$1 flags=""
  [ "$1" = native ] && flags="-C target-cpu=native"
  (cd "$root" && RUSTFLAGS="$flags" CARGO_TARGET_DIR="$dir" cargo bench -q -p generated-examples \
    --features bench --bench peers -- --warm-up-time 1 --measurement-time 2 --output-format bencher)
}
echo "building ours (native and baseline) ..." >&2
for tag in native base; do bench "$tag" > /dev/null; done

# CasADi: generated and compiled once per model and flag set (the first run is discarded).
echo "building CasADi's C ..." >&2
for spec in $models; do
  m=${spec%%:*} txt=${spec#*:}
  for tag in native base; do
    flags="-O3 -march=native"
    [ "$tag" = base ] && flags="-O3"
    CASADI_CFLAGS="$flags" "$py" "$shared/casadi-bench/casadi_bench.py" \
      "$shared/pinocchio-bench/models/$txt" "$out/casadi-$m-$tag" "$calls" > "$out/casadi-$m-$tag.build.txt"
  done
done
echo "building Pinocchio ..." >&2
bash "$shared/pinocchio-bench/run.sh" /dev/null > /dev/null 2>&1 || true
pin=${XDG_CACHE_HOME:-$HOME/.cache}/dyngen-pinocchio/pin_bench

for r in $(seq "$rounds"); do
  echo "round $r of $rounds ..." >&2
  for spec in $models; do
    m=${spec%%:*} txt=${spec#*:}
    for tag in native base; do
      "$out/casadi-$m-$tag/bench" "$calls" 2> /dev/null > "$out/r$r-casadi-$m-$tag.txt"
    done
    "$pin" "$shared/pinocchio-bench/models/$txt" $((calls / 4)) 5 > "$out/r$r-pin-$m.txt"
  done
  for tag in native base; do bench "$tag" > "$out/r$r-ours-$tag.txt"; done
done

# The median over rounds of the values that the command prints, one per round.
median() { sort -g | awk '{ v[NR] = $1 } END { if (NR == 0) print "nan"; else if (NR % 2) print v[(NR + 1) / 2]; else print (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }
casadi() { for r in $(seq "$rounds"); do awk -v f="$3" '$1 == f { print $3 }' "$out/r$r-casadi-$1-$2.txt"; done | median; }
ours() { for r in $(seq "$rounds"); do awk -v f="$1/$3" '$2 == f { gsub(",", "", $5); print $5 }' "$out/r$r-ours-$2.txt"; done | median; }
pinocchio() { # the fastest variant of a Pinocchio algorithm, per round
  for r in $(seq "$rounds"); do
    awk -v f="$2" 'index($1, f) == 1 && ($1 == f || substr($1, length(f) + 1, 1) == "(") {
      for (i = 2; i <= NF; i++) if ($i == "median") { v = $(i + 1); if (best == "" || v + 0 < best + 0) best = v } }
      END { print best }' "$out/r$r-pin-$1.txt"
  done | median
}
declare -A pinname=([inverse_dynamics]=rnea [inertia]=crba [coriolis]=computeCoriolisMatrix
  [gravity]=computeGeneralizedGravity [forward_dynamics]=aba
  [inverse_dynamics_derivatives]=computeRNEADerivatives [inertia_inverse]=computeMinverse
  [forward_dynamics_derivatives]=computeABADerivatives)

echo "One sitting, $(date -u +%Y-%m-%d), $rounds interleaved rounds, ns/call (medians); load average $(cut -d' ' -f1-3 /proc/loadavg)."
for spec in $models; do
  m=${spec%%:*}
  echo
  echo "$m:"
  echo
  echo "| function | ours native | CasADi -O3 -march=native | ratio | ours default flags | CasADi -O3 | ratio | Pinocchio (native) | ratio |"
  echo "|---|---|---|---|---|---|---|---|---|"
  for f in $fns; do
    on=$(ours "$m" native "$f") cn=$(casadi "$m" native "$f")
    ob=$(ours "$m" base "$f") cb=$(casadi "$m" base "$f")
    p=$(pinocchio "$m" "${pinname[$f]}")
    awk -v f="$f" -v on="$on" -v cn="$cn" -v ob="$ob" -v cb="$cb" -v p="$p" 'BEGIN {
      printf "| %s | %.0f | %.0f | %.2f× | %.0f | %.0f | %.2f× | %.0f | %.1f× |\n", f, on, cn, cn / on, ob, cb, cb / ob, p, p / on }'
  done
done
echo
echo "PUMA 560 in f32 (scalar = f32), ns/call: native | default flags:"
echo
echo "| function | f32 native | f32 default flags | f64 native | f64 default flags |"
echo "|---|---|---|---|---|"
for f in $fns gravity_jacobian trig_new; do
  a=$(ours puma560_rigid_f32 native "$f") b=$(ours puma560_rigid_f32 base "$f")
  c=$(ours puma560_rigid native "$f") d=$(ours puma560_rigid base "$f")
  printf '| %s | %.0f | %.0f | %.0f | %.0f |\n' "$f" "$a" "$b" "$c" "$d"
done
echo
echo "Trig::new: Panda native $(ours panda native trig_new) ns, default $(ours panda base trig_new) ns; PUMA 560 native $(ours puma560_rigid native trig_new) ns, default $(ours puma560_rigid base trig_new) ns."
