#!/usr/bin/env bash
# Measures what a downstream user of `dynamics!` waits for (issue 14, item 1): a fresh crate
# with one `dynamics!("puma560.yaml")` and the README's profile settings, built from nothing
# (its own target directory, the generator from this checkout), then rebuilt after touching
# its source (the macro expands again). Prints the times; also the macro's dependency count.
#
# usage: scripts/downstream.sh [REBUILDS]   (default 3; about 1 min on 2 cores)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
n=${1:-3}
dir=$(mktemp -d /tmp/dyngen-downstream.XXXXXX)
trap 'rm -rf "$dir"' EXIT
mkdir -p "$dir/src"
cp "$root/robots/puma560.yaml" "$dir/"
cat > "$dir/Cargo.toml" <<TOML
[package]
name = "downstream"
version = "0.1.0"
edition = "2021"

[dependencies]
dyngen-macros = { path = "$root/dyngen-macros" }

[profile.dev.package.dyngen]
opt-level = 3
debug-assertions = false
overflow-checks = false

[profile.release.package.dyngen]
opt-level = 3
TOML
cat > "$dir/src/main.rs" <<'RS'
dyngen_macros::dynamics!("puma560.yaml");
fn main() {
    let tau = puma560::inverse_dynamics(&[0.1; 6], &[0.2; 6], &[0.3; 6]);
    println!("{tau:?}");
}
RS
# The lock file of this checkout, so that the versions are the ones CI tests.
cp "$root/Cargo.lock" "$dir/Cargo.lock"
cd "$dir"
deps=$(cd "$root" && cargo tree -p dyngen-macros -e normal --prefix none | sort -u | wc -l)
echo "dyngen-macros normal dependencies (cargo tree, unique): $deps"
t0=$(date +%s.%N)
cargo build -q --offline 2>/dev/null || cargo build -q
t1=$(date +%s.%N)
printf 'first build: %.1f s\n' "$(echo "$t1 - $t0" | bc)"
for k in $(seq 1 "$n"); do
  touch src/main.rs
  t0=$(date +%s.%N)
  cargo build -q --offline
  t1=$(date +%s.%N)
  printf 'rebuild %d after touching the source: %.2f s\n' "$k" "$(echo "$t1 - $t0" | bc)"
done
./target/debug/downstream > /dev/null
