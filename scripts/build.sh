#!/usr/bin/env bash
# Configures and builds magchain into a build folder (default: build).
# Usage: scripts/build.sh [BUILD_DIR] [extra cmake arguments...]
# MAGCHAIN_BUILD_TARGET=T builds only target T (default: everything).
set -euo pipefail
cd "$(dirname "$0")/.."
dir=${1:-build}
shift || true
cmake -S . -B "$dir" -G "Unix Makefiles" -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
target=()
if [ -n "${MAGCHAIN_BUILD_TARGET:-}" ]; then target=(--target "$MAGCHAIN_BUILD_TARGET"); fi
cmake --build "$dir" -j "$(nproc)" "${target[@]}"
