#!/usr/bin/env bash
# Idempotent set-up for building and testing on a fresh Debian machine:
# the wasm32 target, the wasm-bindgen CLI that matches Cargo.lock, Debian packages
# (Mesa's lavapipe for CPU rendering of UI snapshots, Chromium for the page tests)
# and the npm packages (Playwright's driver, pngjs, binaryen's wasm-opt).
#
# `setup.sh --web` sets up only what building the page needs (no Debian packages).
set -euo pipefail
cd "$(dirname "$0")/.."
web_only=false
[ "${1:-}" = "--web" ] && web_only=true

rustup target list --installed | grep -qx wasm32-unknown-unknown || rustup target add wasm32-unknown-unknown

want=$(grep -A1 '^name = "wasm-bindgen"$' Cargo.lock | sed -n 's/^version = "\(.*\)"/\1/p')
if ! wasm-bindgen --version 2>/dev/null | grep -q " $want\$"; then
  # Without --locked: a locked dependency of the CLI is missing from the registry here.
  cargo install wasm-bindgen-cli --version "=$want"
fi

missing=()
$web_only || for pkg in mesa-vulkan-drivers chromium; do
  dpkg -s "$pkg" >/dev/null 2>&1 || missing+=("$pkg")
done
if [ ${#missing[@]} -gt 0 ]; then
  if [ "$(id -u)" = 0 ]; then
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${missing[@]}"
  else
    echo "setup: please install ${missing[*]} (apt-get install -y ${missing[*]})" >&2
    exit 1
  fi
fi

command -v node >/dev/null || { echo "setup: Node.js is needed (apt-get install -y nodejs)" >&2; exit 1; }
if [ ! -d node_modules/playwright-core ] || [ ! -d node_modules/pngjs ] || [ ! -x node_modules/.bin/wasm-opt ]; then
  npm ci --no-audit --no-fund
fi
