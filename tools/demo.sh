#!/usr/bin/env bash
# Installs what is missing, builds, and runs the main demo: the paper's controller
# (configs/graphs/walk_impedance.xml) walking 6 steps on flat ground in MuJoCo. Writes
# out/demo/summary.json, out/demo/log/*.csv and out/demo/walk_overview.png.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install_deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j2
mkdir -p out/demo
build/bin/wbc_host configs/graphs/walk_impedance.xml --log out/demo/log --summary out/demo/summary.json
/usr/bin/python3 tools/plot_walk.py out/demo/log -o out/demo/walk_overview.png
grep -E '"(success|steps_completed|base_final_pos|realtime_factor)"' out/demo/summary.json
echo "summary: out/demo/summary.json, logs: out/demo/log/, figure: out/demo/walk_overview.png"
