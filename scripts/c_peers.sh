#!/usr/bin/env bash
# dyngen's C output against CasADi's generated C (../shared/casadi-bench), in one sitting, with
# the same compiler and flags: the rigid PUMA 560 (generated-examples/benches/puma560_rigid.yaml,
# the data of ../shared/pinocchio-bench/models/puma560.txt) and the Panda (robots/panda.yaml, the
# data of models/panda.txt). For each flag set (gcc -O3 -march=native, -O3, -O2) and model: CasADi's
# bench, then ours with the same harness method (1024 random states in [-1, 1], τ for forward
# dynamics from inverse_dynamics, median and min of 5 runs of NCALLS calls). Prints a markdown table
# of medians and CasADi / dyngen ratios, then gcc -O2's compile time of the C of a 20-joint chain.
#   scripts/c_peers.sh [NCALLS]     (from anywhere; default 300000 calls per run)
# Needs gcc and a python with casadi and numpy ($CASADI_PYTHON, default /work/pinvenv/bin/python,
# else the venv of ../shared/casadi-bench/run.sh).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
shared=${DYNGEN_SHARED:-$root/../shared}
calls=${1:-300000}
py=${CASADI_PYTHON:-/work/pinvenv/bin/python}
[ -x "$py" ] || py=${XDG_CACHE_HOME:-$HOME/.cache}/dyngen-casadi/bin/python
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
(cd "$root" && cargo build -q -p dyngen-cli)
dyngen=$root/target/debug/dyngen
fns="inverse_dynamics inertia coriolis gravity forward_dynamics inverse_dynamics_derivatives inertia_inverse forward_dynamics_derivatives"

# The harness of one generated C module: the same method as casadi_bench.py's.
harness() { # NAME N
  local m=$1 n=$2
  cat <<EOF
#define _POSIX_C_SOURCE 199309L
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
#include "$m.h"
#define N $n
static double now(void) { struct timespec t; clock_gettime(CLOCK_MONOTONIC, &t); return t.tv_sec * 1e9 + t.tv_nsec; }
static unsigned long long s = 0x9E3779B97F4A7C15ULL;
static double rnd(void) { s ^= s << 13; s ^= s >> 7; s ^= s << 17; return ((s >> 11) * (1.0 / 9007199254740992.0)) * 2 - 1; }
static int cmp(const void* a, const void* b) { double x = *(const double*)a, y = *(const double*)b; return (x > y) - (x < y); }
static double Q[1024][N], V[1024][N], A[1024][N], T[1024][N], out[3][N][N];
#define BENCH(name, call) do { double runs[5]; for (int r = 0; r < 5; r++) { double t0 = now(); \\
  for (long i = 0; i < calls; i++) { int k = i & 1023; call; acc += out[0][0][N - 1]; } \\
  runs[r] = (now() - t0) / calls; } qsort(runs, 5, sizeof(double), cmp); \\
  printf("  %-30s median %8.1f ns/call   min %8.1f ns/call\n", name, runs[2], runs[0]); } while (0)
int main(int argc, char** argv) {
  long calls = argc > 1 ? atol(argv[1]) : 1000000;
  double acc = 0;
  for (int k = 0; k < 1024; k++)
    for (int j = 0; j < N; j++) { Q[k][j] = rnd(); V[k][j] = rnd(); A[k][j] = rnd(); }
  for (int k = 0; k < 1024; k++) ${m}_inverse_dynamics(Q[k], V[k], A[k], T[k]);
  BENCH("inverse_dynamics", ${m}_inverse_dynamics(Q[k], V[k], A[k], out[0][0]));
  BENCH("inertia", ${m}_inertia(Q[k], out[0]));
  BENCH("coriolis", ${m}_coriolis(Q[k], V[k], out[0]));
  BENCH("gravity", ${m}_gravity(Q[k], out[0][0]));
  BENCH("forward_dynamics", ${m}_forward_dynamics(Q[k], V[k], T[k], out[0][0]));
  BENCH("inverse_dynamics_derivatives", ${m}_inverse_dynamics_derivatives(Q[k], V[k], A[k], out[0], out[1]));
  BENCH("inertia_inverse", ${m}_inertia_inverse(Q[k], out[0]));
  BENCH("forward_dynamics_derivatives", ${m}_forward_dynamics_derivatives(Q[k], V[k], T[k], out[0], out[1], out[2]));
  fprintf(stderr, "%g\n", acc);
  return 0;
}
EOF
}

# The reference state of a model file (q, q̇, q̈, τ rows after the links) checked on our C.
check() { # NAME N MODEL.txt DIR
  local m=$1 n=$2 model=$3 d=$4
  awk -v n="$n" 'NR == 1 { next } NR == 2 { next } NR <= 2 + n { next } NR <= 6 + n { print }' "$model" > "$d/ref.txt"
  cat > "$d/check.c" <<EOF
#include <stdio.h>
#include <math.h>
#include "$m.h"
int main(void) {
  double x[4][$n], y[$n], e = 0, s = 1; int i, j;
  FILE *f = fopen("$d/ref.txt", "r");
  for (i = 0; i < 4; i++) for (j = 0; j < $n; j++) if (fscanf(f, "%lf", &x[i][j]) != 1) return 2;
  ${m}_inverse_dynamics(x[0], x[1], x[2], y);
  for (j = 0; j < $n; j++) { e = fmax(e, fabs(y[j] - x[3][j])); s = fmax(s, fabs(x[3][j])); }
  printf("  |inverse_dynamics - reference tau| rel %.1e\n", e / s);
  return e / s < 1e-9 ? 0 : 1;
}
EOF
  gcc -O2 -o "$d/check" "$d/check.c" "$d/$m.c" -lm && "$d/check"
}

declare -A casadi ours
for spec in "puma560_rigid:$root/generated-examples/benches/puma560_rigid.yaml:puma560.txt" \
  "panda:$root/robots/panda.yaml:panda.txt"; do
  IFS=: read -r m yaml txt <<< "$spec"
  d=$out/$m
  mkdir -p "$d"
  "$dyngen" generate "$yaml" --lang c -o "$d" > /dev/null
  n=$(awk '/^#define [A-Z0-9_]*_N / { print $3 }' "$d/$m.h")
  echo "$m (n = $n):"
  check "$m" "$n" "$shared/pinocchio-bench/models/$txt" "$d"
  harness "$m" "$n" > "$d/bench.c"
  for flags in "-O3 -march=native" "-O3" "-O2"; do
    key="$m|$flags"
    CASADI_CFLAGS="$flags" "$py" "$shared/casadi-bench/casadi_bench.py" \
      "$shared/pinocchio-bench/models/$txt" "$out/casadi-$m" "$calls" > "$d/casadi.txt"
    t0=$(date +%s.%N)
    # shellcheck disable=SC2086
    gcc -std=c99 $flags -o "$d/bench" "$d/bench.c" "$d/$m.c" -lm
    t1=$(date +%s.%N)
    "$d/bench" "$calls" 2> /dev/null > "$d/ours.txt"
    echo "  gcc $flags: dyngen's C compiled in $(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.1f", b - a }') s; CasADi's: $(grep -o 'gcc .* in [0-9.]* s' "$d/casadi.txt")"
    for f in $fns; do
      casadi[$key|$f]=$(awk -v f="$f" '$1 == f { print $3 }' "$d/casadi.txt")
      ours[$key|$f]=$(awk -v f="$f" '$1 == f { print $3 }' "$d/ours.txt")
    done
  done
done
echo
for m in puma560_rigid panda; do
  echo "$m, ns/call (medians), dyngen C | CasADi C | CasADi / dyngen:"
  echo "| function | -O3 -march=native | -O3 | -O2 |"
  echo "|---|---|---|---|"
  for f in $fns; do
    row="| $f |"
    for flags in "-O3 -march=native" "-O3" "-O2"; do
      k="$m|$flags|$f"
      row+=$(awk -v d="${ours[$k]}" -v c="${casadi[$k]}" 'BEGIN { printf " %.0f / %.0f = %.2f× |", d, c, c / d }')
    done
    echo "$row"
  done
  echo
done

# Compile time: the C of a 20-joint chain (modified DH, twists 0, ±π/2), derivatives included.
python3 - > "$out/chain20.yaml" <<'EOF'
import random
random.seed(20)
print("name: chain20\ndh: modified\ngravity: [0, 0, -9.81]\nlinks:")
for i in range(20):
    alpha = ["0", "pi/2", "-pi/2"][i % 3]
    a = round(random.uniform(0.05, 0.3), 3) if i % 2 else 0
    d = round(random.uniform(0.05, 0.3), 3) if i % 3 == 1 else 0
    m = round(random.uniform(0.5, 3), 3)
    c = [round(random.uniform(-0.05, 0.05), 3) for _ in range(3)]
    p = [round(random.uniform(0.01, 0.02), 4) for _ in range(3)]
    print(f'  - {{joint: revolute, a: {a}, alpha: "{alpha}", d: {d}, theta: 0, mass: {m}, '
          f'com: [{c[0]}, {c[1]}, {c[2]}], inertia: [{p[0]}, {p[1]}, {p[2]}, 0, 0, 0]}}')
EOF
t0=$(date +%s.%N)
"$dyngen" generate "$out/chain20.yaml" --lang c -o "$out/chain20" > /dev/null
t1=$(date +%s.%N)
/usr/bin/time -f "%e s, %M kB peak" gcc -std=c99 -O2 -c "$out/chain20/chain20.c" -o "$out/chain20.o" 2> "$out/time.txt"
echo "chain20: generated in $(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.1f", b - a }') s, $(wc -c < "$out/chain20/chain20.c") bytes of C; gcc -O2: $(tail -1 "$out/time.txt")"
