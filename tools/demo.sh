#!/usr/bin/env bash
# Installs what is missing, builds, and runs the main demo: the paper's controller
# (configs/graphs/walk_impedance.xml) walking onto and off a 5 cm box it does not know about,
# then the same scene on 4 cm with and without the compensator for the paper's figures.
# Writes out/demo/summary.json, out/demo/log/, out/demo/walk_overview.png and out/demo/figures/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install_deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j2
mkdir -p out/demo
scene=(--set sim.scene=configs/scenes/step_obstacle.xml)
build/bin/wbc_host configs/graphs/walk_impedance.xml "${scene[@]}" --set sim.scene.obstacle.height=0.05 \
  --log out/demo/log --summary out/demo/summary.json
/usr/bin/python3 tools/plot_walk.py out/demo/log -o out/demo/walk_overview.png
for c in qp_only impedance; do
  build/bin/wbc_host "configs/graphs/walk_$c.xml" "${scene[@]}" --set sim.scene.obstacle.height=0.04 \
    --quiet --log "out/demo/obstacle4cm_$c" --summary "out/demo/obstacle4cm_$c.json"
done
/usr/bin/python3 tools/paper_figures.py out/demo/obstacle4cm_qp_only out/demo/obstacle4cm_impedance -o out/demo/figures
grep -E '"(success|steps_completed|base_final_pos|realtime_factor)"' out/demo/summary.json
echo "summary: out/demo/summary.json, logs: out/demo/log/, figures: out/demo/walk_overview.png, out/demo/figures/"
