#!/usr/bin/env bash
# The long fuzz run of issue 28 (class 12): the library's structured fuzzers with fresh random
# cases (DYNGEN_FUZZ_RANDOM=1) in a release build, the loading faces at 10⁶ cases each, the
# faces that derive the model, print it and generate code (10 to 150 ms a case) at 2,000, and the
# command line's fuzzer at 10³ runs of each subcommand. Prints each test's cases and time.
#
# usage: scripts/fuzz_long.sh [LOAD_CASES] [DEEP_CASES] [CLI_CASES]   (defaults 1000000 2000 1000)
set -euo pipefail
cd "$(dirname "$0")/.."
load=${1:-1000000}
deep=${2:-2000}
cli=${3:-1000}
export DYNGEN_FUZZ_RANDOM=1
cargo build -q --release -p dyngen --test fuzz -p dyngen-cli --test fuzz
run() { # cases package test filter
  local t0 t1
  t0=$(date +%s.%N)
  PROPTEST_CASES=$1 cargo test -q --release -p "$2" --test fuzz -- --exact "$3" > /tmp/fuzz_long.$$ 2>&1 ||
    { cat /tmp/fuzz_long.$$; rm -f /tmp/fuzz_long.$$; exit 1; }
  t1=$(date +%s.%N)
  rm -f /tmp/fuzz_long.$$
  python3 -c "import sys; print(f'{sys.argv[1]:>9} cases  {float(sys.argv[3]) - float(sys.argv[2]):8.1f} s  {sys.argv[4]}')" "$1" "$t0" "$t1" "$3"
}
for t in random_descriptions_never_panic garbage_never_panics random_urdf_never_panics; do
  run "$load" dyngen "$t"
done
for t in numeric_edits_reach_the_model_and_codegen_without_panics macro_expansion_never_panics \
  hostile_names_are_bounded_errors_or_code_that_parses hostile_file_names_never_become_code; do
  run "$deep" dyngen "$t"
done
for t in $(cargo test -q --release -p dyngen-cli --test fuzz -- --list 2>/dev/null | sed -n 's/: test$//p'); do
  run "$cli" dyngen-cli "$t"
done
