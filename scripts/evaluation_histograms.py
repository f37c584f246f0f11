#!/usr/bin/env python3
"""Text histograms of a `grasp sim repeatability --output` JSONL (thesis Figures 9-1 … 9-5).

    scripts/evaluation_histograms.py SAMPLES.jsonl [--bins 15]

One histogram per variable: the target centroids (stationary test, Figure 9-1),
the block centre's translation and (7-6 … 7-8) angles in the pose camera's frame
(Figures 9-2, 9-3), and for the grasp test the offsets p⁻¹·o from the perfect pose
(Figures 9-4, 9-5). Standard library only.
"""
import argparse
import json
import math
import sys


def histogram(name, unit, values, bins):
    if not values:
        return f"{name}: no samples\n"
    lo, hi = min(values), max(values)
    mean = sum(values) / len(values)
    std = math.sqrt(sum((v - mean) ** 2 for v in values) / max(len(values) - 1, 1))
    width = (hi - lo) / bins if hi > lo else 1.0
    counts = [0] * bins
    for v in values:
        counts[min(int((v - lo) / width), bins - 1) if hi > lo else 0] += 1
    top = max(counts)
    out = [f"{name} [{unit}]: n = {len(values)}, mean = {mean:.6g}, std = {std:.3g}"]
    for k, c in enumerate(counts):
        left = lo + k * width
        out.append(f"  {left:12.6g} | {'#' * round(40 * c / top) if top else ''} {c}")
    return "\n".join(out) + "\n"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("samples")
    parser.add_argument("--bins", type=int, default=15)
    args = parser.parse_args()
    rows = []
    with open(args.samples, encoding="utf-8") as f:
        for number, line in enumerate(f, 1):
            try:
                rows.append(json.loads(line))
            except json.JSONDecodeError as e:
                sys.exit(f"{args.samples}:{number}: not JSON ({e.msg})")
    ok = [r for r in rows if r.get("ok")]
    print(f"{args.samples}: {len(ok)} of {len(rows)} samples with a pose\n")
    ids = sorted({int(i) for r in ok for i in r["centroids_px"]})
    for i in ids:
        for axis, name in enumerate("XY"):
            values = [r["centroids_px"][str(i)][axis] for r in ok if str(i) in r["centroids_px"]]
            print(histogram(f"target {i} centroid {name}", "px", values, args.bins))
    for axis, name in enumerate("XYZ"):
        print(histogram(f"centre {name} in the camera frame", "mm", [1e3 * r["X_C_centre"][axis][3] for r in ok],
                        args.bins))
    for axis, name in enumerate(("θx", "θy", "θz")):
        print(histogram(f"{name} (7-6 … 7-8) in the camera frame", "rad", [r["angles_rad"][axis] for r in ok],
                        args.bins))
    with_offset = [r for r in ok if r.get("offset")]
    for axis, name in enumerate("XYZ"):
        print(histogram(f"offset p⁻¹·o {name}", "mm", [1e3 * r["offset"]["translation_m"][axis] for r in with_offset],
                        args.bins) if with_offset else "", end="")
    for axis, name in enumerate(("θx", "θy", "θz")):
        print(histogram(f"offset p⁻¹·o {name}", "rad", [r["offset"]["angles_rad"][axis] for r in with_offset],
                        args.bins) if with_offset else "", end="")


if __name__ == "__main__":
    main()
