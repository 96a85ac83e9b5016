#!/usr/bin/env bash
# Installs what is missing, builds, and runs the demo graph; writes out/demo/summary.json and
# out/demo/log/*.csv.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install_deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j2
mkdir -p out/demo
build/bin/wbc_host configs/graphs/example.xml --log out/demo/log --summary out/demo/summary.json
echo "summary: out/demo/summary.json, logs: out/demo/log/"
