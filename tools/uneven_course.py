#!/usr/bin/python3
"""Seeded random courses of boxes on the footsteps of the default straight walk (a scene file for
sim.scene): the paper's "uneven terrain with multiple obstacles consecutively", unknown to the
controller.

    /usr/bin/python3 tools/uneven_course.py --seed 3 -o /tmp/course.xml
    build/bin/wbc_host configs/graphs/walk_uneven.xml --set sim.scene=/tmp/course.xml

The footsteps are those of LipmPlanner with its defaults (first foot left, footprint k at
x = (k + 1) * stride, y = +-foot_y, the last step beside the one before). Boxes go under randomly
chosen footprints, not the first one or the last two (start and stop on the ground); a box is
either under one footprint (0.26 x 0.20 m) or, with probability --span, under two consecutive
ones (left and right, 0.61 x 0.40 m). Heights are uniform in [--min-height, --max-height] (its top
above the ground), tilts about x and y uniform in [-max-tilt, max-tilt] degrees. The same seed and
options give the same file.
"""
import argparse
import random
import sys

FOOTPRINT = (0.26, 0.20)  # a box under one footprint, x by y (the sole is 0.20 x 0.10)


def footprints(steps, stride, foot_y):
    """(x, y) of every footstep, as LipmPlanner lays them out (first foot left)."""
    out = []
    for k in range(steps):
        y = foot_y if k % 2 == 0 else -foot_y
        x = (k + 1) * stride if k < steps - 1 else k * stride
        out.append((x, y))
    return out


def course(seed, steps=16, stride=0.35, foot_y=0.09, boxes=10, min_height=0.01, max_height=0.05,
           max_tilt=15.0, span=0.3):
    """The boxes of one course: a list of dicts with the scene's box attributes."""
    if not 0 < min_height <= max_height:
        raise ValueError("need 0 < min_height <= max_height")
    rng = random.Random(seed)
    feet = footprints(steps, stride, foot_y)
    free = list(range(1, steps - 2))  # footprints a box may go under
    rng.shuffle(free)
    taken, out = set(), []
    for k in free:
        if len(out) == boxes:
            break
        if k in taken:
            continue
        two = rng.random() < span and k + 1 < steps - 2 and k + 1 not in taken
        ks = (k, k + 1) if two else (k,)
        taken.update(ks)
        xs = [feet[i][0] for i in ks]
        ys = [feet[i][1] for i in ks]
        size_x = max(xs) - min(xs) + FOOTPRINT[0]
        size_y = FOOTPRINT[1] if not two else 2 * foot_y + FOOTPRINT[1] + 0.02
        out.append({
            "name": f"box{len(out)}_step{'_'.join(map(str, ks))}",
            "x": round(0.5 * (min(xs) + max(xs)), 4), "y": round(sum(ys) / len(ys), 4),
            "height": round(rng.uniform(min_height, max_height), 4),
            "size_x": round(size_x, 4), "size_y": round(size_y, 4),
            "tilt_x_deg": round(rng.uniform(-max_tilt, max_tilt), 2),
            "tilt_y_deg": round(rng.uniform(-max_tilt, max_tilt), 2),
        })
    return out


def scene_xml(boxes, comment):
    lines = [f"<!-- {comment} -->", "<scene>"]
    for b in boxes:
        attrs = " ".join(f'{k}="{v}"' for k, v in b.items())
        lines.append(f"  <box {attrs}/>")
    lines.append("</scene>")
    return "\n".join(lines) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--seed", type=int, required=True)
    ap.add_argument("--steps", type=int, default=16, help="footsteps of the walk (planner.steps)")
    ap.add_argument("--stride", type=float, default=0.35, help="planner.stride (m)")
    ap.add_argument("--foot-y", type=float, default=0.09, help="half the distance between the feet (m)")
    ap.add_argument("--boxes", type=int, default=10, help="number of boxes (fewer if the footprints run out)")
    ap.add_argument("--min-height", type=float, default=0.01, help="m")
    ap.add_argument("--max-height", type=float, default=0.05, help="m")
    ap.add_argument("--max-tilt", type=float, default=15.0, help="deg, about x and about y")
    ap.add_argument("--span", type=float, default=0.3, help="probability that a box spans two footprints")
    ap.add_argument("-o", "--out", default="-", help="scene file to write (- : stdout)")
    a = ap.parse_args()
    if a.steps < 4:
        sys.exit("--steps: at least 4 (boxes skip the first footprint and the last two)")
    try:
        boxes = course(a.seed, a.steps, a.stride, a.foot_y, a.boxes, a.min_height, a.max_height, a.max_tilt, a.span)
    except ValueError as e:
        sys.exit(f"--min-height/--max-height: {e}")
    text = scene_xml(boxes, f"tools/uneven_course.py --seed {a.seed} --steps {a.steps} --stride {a.stride} "
                            f"--boxes {a.boxes} --min-height {a.min_height} --max-height {a.max_height} "
                            f"--max-tilt {a.max_tilt} --span {a.span}")
    if a.out == "-":
        sys.stdout.write(text)
    else:
        with open(a.out, "w") as f:
            f.write(text)


if __name__ == "__main__":
    main()
