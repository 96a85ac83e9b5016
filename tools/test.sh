#!/usr/bin/env bash
# Installs what is missing, builds everything (Release) and runs the test suite.
# The fuzz test is not part of it: ctest --test-dir build -C Fuzz -L fuzz
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install_deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j2
ctest --test-dir build -j2 --output-on-failure --timeout 900
