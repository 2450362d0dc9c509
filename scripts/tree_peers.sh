#!/usr/bin/env bash
# The tree and free-flyer comparison of issue 29 (item 9) in one sitting: our generated
# functions (a fresh downstream crate, criterion, each call on the next of 1024 random states)
# against Pinocchio (../shared/pinocchio-bench/pin_tree_bench.cpp) and the CasADi-generated C of
# the same tree algorithms (../shared/casadi-bench/casadi_tree_bench.py), on the floating Solo-12
# (its four feet as frames) and the fixed Allegro hand (its four finger tips), at both flag sets:
# native (ours `-C target-cpu=native`, the peers `-O3 -march=native`) and default (ours without
# target-cpu, CasADi's C at `-O3`; Pinocchio is built native only). Prints markdown tables of
# medians (ns/call) with the ratios.
#   scripts/tree_peers.sh [PYTHON]   (PYTHON: one with pinocchio 4.1 and casadi 3.8 and
#                                     Pinocchio's C++ headers, e.g. a venv with `pin casadi
#                                     cmeel-eigen`; default python3)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
shared=${DYNGEN_SHARED:-$root/../shared}
py=${1:-python3}
out=${DYNGEN_TREE_OUT:-$(mktemp -d)}
mkdir -p "$out"
exe=$root/target/release/dyngen
(cd "$root" && cargo build -q --release -p dyngen-cli)

# Pinocchio's harness, built once (about 8 minutes on 2 cores).
pin=$out/pin_tree_bench
if [ ! -x "$pin" ]; then
  P=$("$py" -c 'import cmeel, os; print(os.path.join(os.path.dirname(cmeel.__path__[0]), "cmeel.prefix"))')
  DEFS="-DBOOST_MPL_LIMIT_LIST_SIZE=30 -DBOOST_MPL_LIMIT_VECTOR_SIZE=30 -DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS -DBOOST_FUSION_INVOKE_MAX_ARITY=12"
  # shellcheck disable=SC2086
  g++ -std=c++17 -O3 -march=native -DNDEBUG $DEFS -isystem "$P/include" -isystem "$P/include/eigen3" \
    "$shared/pinocchio-bench/pin_tree_bench.cpp" -o "$pin" 2>/dev/null
fi

robots=(
  "solo12|$shared/urdf/solo12.urdf|--floating|FL_FOOT,FR_FOOT,HL_FOOT,HR_FOOT"
  "allegro|$shared/urdf/allegro_right_hand.urdf||link_3.0_tip,link_7.0_tip,link_11.0_tip,link_15.0_tip"
)

# The downstream crate: both modules and one criterion bench.
crate=$out/crate
mkdir -p "$crate/src" "$crate/benches"
cat > "$crate/Cargo.toml" <<EOF
[package]
name = "tree-peers"
version = "0.0.0"
edition = "2021"
publish = false
[dependencies]
[dev-dependencies]
criterion = { version = "0.5", default-features = false, features = ["cargo_bench_support"] }
rand = "0.8"
[[bench]]
name = "trees"
harness = false
[profile.bench]
codegen-units = 16
[workspace]
EOF
cp "$root/Cargo.lock" "$crate/Cargo.lock"
: > "$crate/src/lib.rs"
for r in "${robots[@]}"; do
  IFS='|' read -r name urdf fl frames <<<"$r"
  # shellcheck disable=SC2086
  "$exe" generate "$urdf" $fl --frames "$frames" --module "$name" -o "$crate/src/$name.rs"
  echo "include!(\"$name.rs\");" >> "$crate/src/lib.rs"
  # shellcheck disable=SC2086
  "$py" "$root/scripts/pin_tree_model.py" "$urdf" "$out/$name.txt" $fl --frames "$frames"
done
cat > "$crate/benches/trees.rs" <<'EOF'
use criterion::{black_box, criterion_group, criterion_main, BenchmarkId, Criterion};
use rand::{Rng, SeedableRng};

macro_rules! robot {
    ($c:ident, $m:ident, $floating:expr) => {{
        use tree_peers::$m::*;
        let mut rng = rand::rngs::StdRng::seed_from_u64(1);
        let states: Vec<([f64; NQ], [f64; NV], [f64; NV], [f64; NV])> = (0..1024)
            .map(|_| {
                let mut q: [f64; NQ] = core::array::from_fn(|_| rng.gen_range(-1.0..1.0));
                if $floating {
                    let n = q[3..7].iter().map(|x| x * x).sum::<f64>().sqrt();
                    q[3..7].iter_mut().for_each(|x| *x /= n);
                }
                let mut v = || -> [f64; NV] { core::array::from_fn(|_| rng.gen_range(-1.0..1.0)) };
                let (a, b) = (v(), v());
                let t = inverse_dynamics(&q, &a, &b);
                (q, a, b, t)
            })
            .collect();
        let mut g = $c.benchmark_group(stringify!($m));
        macro_rules! time {
            ($name:literal, |$s:ident| $call:expr) => {{
                let mut k = 0usize;
                g.bench_function(BenchmarkId::from_parameter($name), |b| {
                    b.iter(|| {
                        k = (k + 1) & 1023;
                        let $s = black_box(&states[k]);
                        $call
                    })
                });
            }};
        }
        time!("inverse_dynamics", |s| inverse_dynamics(&s.0, &s.1, &s.2));
        time!("inertia", |s| inertia(&s.0));
        time!("nonlinear_effects", |s| nonlinear_effects(&s.0, &s.1));
        time!("gravity", |s| gravity(&s.0));
        time!("forward_dynamics", |s| forward_dynamics(&s.0, &s.1, &s.3));
        time!("inertia_inverse", |s| inertia_inverse(&s.0));
        time!("inverse_dynamics_derivatives", |s| inverse_dynamics_derivatives(&s.0, &s.1, &s.2));
        time!("forward_dynamics_derivatives", |s| forward_dynamics_derivatives(&s.0, &s.1, &s.3));
        time!("centroidal_momentum_matrix", |s| centroidal_momentum_matrix(&s.0));
        time!("centroidal_drift", |s| centroidal_drift(&s.0, &s.1));
        time!("com_jacobian", |s| com_jacobian(&s.0));
        time!("frame_jacobians", |s| frame_jacobians(&s.0));
        time!("frame_drifts", |s| frame_drifts(&s.0, &s.1));
        g.finish();
    }};
}

fn trees(c: &mut Criterion) {
    robot!(c, solo12, true);
    robot!(c, allegro, false);
}

criterion_group!(benches, trees);
criterion_main!(benches);
EOF

bench() { # flags label
  (cd "$crate" && RUSTFLAGS="$1" CARGO_TARGET_DIR="$crate/target-$2" \
    cargo bench -q --bench trees -- --warm-up-time 1 --measurement-time 3 --output-format bencher) \
    > "$out/dyngen-$2.txt"
}
casadi() { # cflags label
  for r in "${robots[@]}"; do
    IFS='|' read -r name urdf fl _ <<<"$r"
    # shellcheck disable=SC2086
    CASADI_CFLAGS="$1" nice -n 0 "$py" "$shared/casadi-bench/casadi_tree_bench.py" "$urdf" \
      "$out/casadi-$name-$2" 200000 $fl > "$out/casadi-$name-$2.txt"
  done
}
# Compile everything first, then time in one sitting, interleaved: ours, the peers, ours again.
bench "-C target-cpu=native" native
bench "" default
casadi "-O3 -march=native" native
casadi "-O3" default
for r in "${robots[@]}"; do
  IFS='|' read -r name _ _ _ <<<"$r"
  "$pin" "$out/$name.txt" 100000 5 > "$out/pinocchio-$name.txt"
done
bench "-C target-cpu=native" native2
bench "" default2

ours() { # file group function -> ns
  awk -v f="$2/$3" '$2 == f { gsub(",", "", $5); print $5 }' "$1"; }
cas() { awk -v f="$2" '$1 == f { for (i = 2; i <= NF; i++) if ($i == "median") { print $(i + 1); exit } }' "$1"; }
pinm() { # the fastest variant of a Pinocchio algorithm
  awk -v f="$2" 'index($1, f) == 1 && ($1 == f || substr($1, length(f) + 1, 1) == "(") {
    for (i = 2; i <= NF; i++) if ($i == "median") { v = $(i + 1); if (best == "" || v + 0 < best + 0) best = v } }
    END { print best }' "$1"; }
lower() { awk -v a="$1" -v b="$2" 'BEGIN { if (b == "" || (a != "" && a + 0 < b + 0)) print a; else print b }'; }
pairs="inverse_dynamics:rnea inertia:crba nonlinear_effects:nonLinearEffects gravity:computeGeneralizedGravity
forward_dynamics:aba inertia_inverse:computeMinverse inverse_dynamics_derivatives:computeRNEADerivatives
forward_dynamics_derivatives:computeABADerivatives centroidal_momentum_matrix:ccrba
centroidal_drift:computeCentroidalMomentumTimeVariation com_jacobian:jacobianCenterOfMass
frame_jacobians:frameJacobians frame_drifts:frameDrifts"
for r in "${robots[@]}"; do
  IFS='|' read -r name _ _ _ <<<"$r"
  echo
  echo "### $name"
  echo
  echo "| function | ours native | CasADi -O3 -march=native | Pinocchio native | CasADi/ours | Pinocchio/ours | ours default | CasADi -O3 | CasADi/ours |"
  echo "|---|---|---|---|---|---|---|---|---|"
  for pair in $pairs; do
    f=${pair%%:*} p=${pair#*:}
    dn=$(lower "$(ours "$out/dyngen-native.txt" "$name" "$f")" "$(ours "$out/dyngen-native2.txt" "$name" "$f")")
    dd=$(lower "$(ours "$out/dyngen-default.txt" "$name" "$f")" "$(ours "$out/dyngen-default2.txt" "$name" "$f")")
    cn=$(cas "$out/casadi-$name-native.txt" "$f") cd=$(cas "$out/casadi-$name-default.txt" "$f")
    q=$(pinm "$out/pinocchio-$name.txt" "$p")
    awk -v f="$f" -v dn="$dn" -v dd="$dd" -v cn="$cn" -v cd="$cd" -v q="$q" -v p="$p" 'BEGIN {
      printf "| %s | %.0f | %s | %.0f (%s) | %s | %.1f× | %.0f | %s | %s |\n", f, dn,
        (cn == "" ? "—" : sprintf("%.0f", cn)), q, p, (cn == "" ? "—" : sprintf("%.2f×", cn / dn)),
        q / dn, dd, (cd == "" ? "—" : sprintf("%.0f", cd)), (cd == "" ? "—" : sprintf("%.2f×", cd / dd)) }'
  done
done
echo
echo "(medians; ours the better of two interleaved criterion runs; raw outputs in $out)"
