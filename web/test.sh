#!/usr/bin/env bash
# Builds the browser bundle and tests it in Debian's Chromium (WebGL2, WebGPU, llvmpipe and a
# browser without either API, all gated):
# see web/test/browser.mjs. Needs what .ci/run installs: the wasm32 target, wasm-bindgen-cli,
# chromium, node and npm. Figures and screenshots go to target/web-test/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash web/build.sh
(cd web && npm ci --no-audit --no-fund --loglevel=error)
OUT_DIR="${OUT_DIR:-target/web-test}" node web/test/browser.mjs web/dist
