#!/usr/bin/env bash
# Builds the browser bundle into web/dist/: index.html, worker.js, ballpass.js (the glue) and
# ballpass_bg.wasm. Needs the wasm32-unknown-unknown target and wasm-bindgen-cli at exactly
# the wasm-bindgen version of Cargo.lock (.ci/run installs both). No wasm-opt: Debian's
# (binaryen 108) rewrites the reference-types table so that the module no longer starts
# ("WebAssembly.Table.set(): Argument 1 is invalid"), and the bundle is within its size goal
# without it.
set -euo pipefail
cd "$(dirname "$0")/.."
version=$(awk '/^name = "wasm-bindgen"$/ { getline; gsub(/[^0-9.]/, ""); print; exit }' Cargo.lock)
have=$(wasm-bindgen --version 2>/dev/null | awk '{ print $2 }' || true)
if [ "$have" != "$version" ]; then
  echo "web/build.sh: wasm-bindgen $version is needed (found: ${have:-none});" >&2
  echo "  cargo install wasm-bindgen-cli --version $version --locked" >&2
  exit 2
fi
cargo rustc -p ballpass --lib --release --target wasm32-unknown-unknown --crate-type cdylib
out=web/dist
rm -rf "$out.tmp"
mkdir -p "$out.tmp"
wasm-bindgen --target web --no-typescript --out-dir "$out.tmp" --out-name ballpass \
  "${CARGO_TARGET_DIR:-target}/wasm32-unknown-unknown/release/ballpass.wasm"
cp web/index.html web/worker.js "$out.tmp/"
rm -rf "$out"
mv "$out.tmp" "$out"
wasm=$(stat -c %s "$out/ballpass_bg.wasm")
gz=$(cat "$out"/* | gzip -9 | wc -c)
echo "web/dist: $(ls "$out" | tr '\n' ' ')"
echo "bundle: wasm $((wasm / 1024)) KiB, all files gzip -9 $((gz / 1024)) KiB"
