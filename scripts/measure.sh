#!/usr/bin/env bash
# Regenerates docs/measurements.md: what a new user and a new contributor wait for, measured
# on this machine from a fresh clone of HEAD (issue 14, items 1, 7 and 10). Nothing in that
# file is edited by hand.
#
#   - the README's first command, from a fresh clone (its own target directory; the crates
#     already downloaded into ~/.cargo);
#   - CI (`.ci/run`: fmt, clippy -D warnings, the README's test command), from nothing, in the
#     same clone, with the number of tests it ran;
#   - the macro's dependency count, a fresh downstream crate's first build and its
#     re-expansions (scripts/downstream.sh);
#   - the longest functions in the crates' src/ (scripts/fn_lengths.py).
#
# usage: scripts/measure.sh [--no-ci]     (about 15 min on 2 cores; 4 min with --no-ci)
# Run it alone: other builds on the machine skew every time in it.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
ci=1
[ "${1:-}" = "--no-ci" ] && ci=0
out="$root/docs/measurements.md"
clone=$(mktemp -d /tmp/dyngen-measure.XXXXXX)
trap 'rm -rf "$clone"' EXIT
git clone -q "$root" "$clone"
commit=$(git -C "$clone" rev-parse --short HEAD)
secs() { python3 -c "import sys; print(f'{float(sys.argv[2]) - float(sys.argv[1]):.1f}')" "$@"; }
minsec() { python3 -c "import sys; s = float(sys.argv[1]); print(f'{int(s // 60)} min {s % 60:04.1f} s ({s:.0f} s)')" "$1"; }

cd "$clone"
t0=$(date +%s.%N)
cargo run -q --release -p dyngen-cli -- print robots/planar2.yaml > /dev/null
first=$(secs "$t0" "$(date +%s.%N)")

ci_line="not measured (--no-ci)"
if [ $ci = 1 ]; then
  rm -rf target
  t0=$(date +%s.%N)
  bash .ci/run > ci.log 2>&1 || { tail -40 ci.log; echo "CI failed" >&2; exit 1; }
  t=$(secs "$t0" "$(date +%s.%N)")
  tests=$(grep -o '^test result: ok\. [0-9]* passed' ci.log | awk '{s += $4} END {print s}')
  ci_line="$(minsec "$t"), $tests tests passed"
fi

down=$(bash "$root/scripts/downstream.sh" 3)
longest=$(cd "$clone" && python3 "$root/scripts/fn_lengths.py" --top 10 dyngen/src dyngen-cli/src dyngen-macros/src dyngen-rt/src)

{
  echo "# Measurements"
  echo
  echo "Written by \`scripts/measure.sh\` (do not edit by hand) on $(date -u +%Y-%m-%d), commit"
  echo "\`$commit\`, $(nproc) cores, $(free -g | awk '/^Mem:/ {print $2}') GiB, $(rustc --version | cut -d' ' -f1-2)."
  echo "Targets are those of issue 14."
  echo
  echo "| what | measured | target |"
  echo "| --- | --- | --- |"
  echo "| README's first command from a fresh clone (release build of the CLI, then \`print\`) | $(minsec "$first") | under 2 min |"
  echo "| CI from nothing (\`.ci/run\`: fmt, clippy, every test) | $ci_line | under 8 min |"
  echo "$down" | awk -F': ' '
    /dependencies/ {print "| `dyngen-macros` normal dependencies (`cargo tree -e normal`, unique) | " $2 " | at most 40 |"}
    /first build/ {print "| fresh downstream crate, first build (one `dynamics!(\"puma560.yaml\")`) | " $2 " | at most 45 s |"}
    /^rebuild/ {r = r (r ? ", " : "") $2}
    END {print "| re-expansion after touching its source (each rebuild) | " r " | at most 0.5 s |"}'
  echo
  echo "Longest functions in the library crates' \`src/\` (lines, signature to closing brace):"
  echo
  echo '```'
  echo "$longest"
  echo '```'
} > "$out"
cat "$out"
