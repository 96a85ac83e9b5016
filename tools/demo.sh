#!/usr/bin/env bash
# Installs what is missing, builds, and runs the main demo: the paper's controller
# (configs/graphs/walk_impedance.xml) walking onto and off a 5 cm box it does not know about,
# then the same scene on 4 cm with and without the compensator for the paper's figures.
# Writes out/demo/summary.json, out/demo/log/, out/demo/walk_overview.png, out/demo/figures/, the
# videos out/demo/walk.mp4 (slow motion at the landing on the box) and out/demo/compare_4cm.mp4
# (QP only beside impedance), out/demo/landing_filmstrip.png, and prints the 5 cm run's landing metrics.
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
/usr/bin/python3 tools/paper_figures.py out/demo/obstacle4cm_qp_only out/demo/obstacle4cm_impedance -o out/demo/figures \
  --summaries out/demo/obstacle4cm_qp_only.json out/demo/obstacle4cm_impedance.json
# Videos: the 5 cm walk (a quarter speed while the right foot lands on the box), the 4 cm runs side
# by side; a filmstrip of the landing, a frame every 50 ms.
build/bin/wbc_render out/demo/log -o out/demo/walk.mp4 --slow 2.0:2.5
build/bin/wbc_render out/demo/obstacle4cm_qp_only --compare out/demo/obstacle4cm_impedance -o out/demo/compare_4cm.mp4 \
  --slow 2.0:2.6
build/bin/wbc_render out/demo/log -o out/demo/landing.mp4 --from 2.05 --to 2.40 --fps 20 --size 240x420 --distance 2.7
ffmpeg -v error -y -i out/demo/landing.mp4 -vf tile=8x1 -frames:v 1 out/demo/landing_filmstrip.png
grep -E '"(success|steps_completed|base_final_pos|realtime_factor)"' out/demo/summary.json
# The landing metrics of the 5 cm run (README "Soft landing"): one line per touchdown.
/usr/bin/python3 -c '
import json
s = json.load(open("out/demo/summary.json"))
for l in s["landings"]:
    print("landing %-5s step %d: planned %s s, contact %s s, peak %.2f x weight, %d contact losses, slip %.1f mm" % (
        l["foot"], l["step"], l["planned_time_s"], l["contact_time_s"], l["peak_fz_over_weight"] or 0,
        l["contact_losses"], 1000 * (l["slip_m"] or 0)))
print("landing peak max %.2f x weight, contact losses %d, slip max %.1f mm" % (s["landing_peak_over_weight_max"],
      s["landing_contact_losses_total"], 1000 * s["landing_slip_max_m"]))'

echo "summary: out/demo/summary.json, logs: out/demo/log/, figures: out/demo/walk_overview.png, out/demo/figures/"
echo "videos: out/demo/walk.mp4, out/demo/compare_4cm.mp4; filmstrip: out/demo/landing_filmstrip.png"
