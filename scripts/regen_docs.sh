#!/usr/bin/env bash
# Rewrites the documentation generated from the code (docs/PARAMETERS.md from
# src/protocol/parameters.def, docs/STAGES.md from src/protocol/stages/*.cpp): builds the
# regen_docs tool in BUILD_DIR (default ./build, configured by scripts/setup.sh or cmake) and
# runs it. The tests Docs.ParametersTableIsGenerated and Docs.StagesTableIsGenerated only
# compare the files with the code; when they fail, run this and commit the docs it rewrote.
# Usage: scripts/regen_docs.sh
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR="${BUILD_DIR:-build}"
if [[ ! -f "$BUILD_DIR/CMakeCache.txt" ]]; then
  echo "regen_docs: no configured build in $BUILD_DIR (run scripts/setup.sh, or set BUILD_DIR)" >&2
  exit 2
fi
cmake --build "$BUILD_DIR" --target regen_docs -j"$(nproc)" >/dev/null
"$BUILD_DIR/tests/regen_docs" docs
