#!/usr/bin/env python3
"""Tables of `grasp sim trial` JSONL records, as Markdown (docs/results.md).

  scripts/summarize_trials.py FILE.jsonl ...

One row per file: trials, held (with the run's tumbling), held at the first
attempt (= the same run without tumbling: a trial's first drop and capture do
not depend on max_tumbles), no-grasp and failure reasons, and for vision
records the mean over trials of the model accuracy (vision model and the
silhouette-only model of the same captures), the range of the capture's view
scale (how far the views moved back for a big object) and the mean trial time.
Standard library only.
"""
import json
import sys
from collections import Counter


def mean(values):
    values = list(values)
    return sum(values) / len(values) if values else float("nan")


def accuracy_cells(records, key):
    acc = [r[key] for r in records if r.get(key)]
    if not acc:
        return ["—"] * 3
    return [
        f"{mean(a['volume_ratio'] for a in acc):.2f}",
        f"{1e3 * mean(a['model_to_surface_m']['mean'] for a in acc):.1f} / {1e3 * mean(a['model_to_surface_m']['p95'] for a in acc):.1f}",
        f"{1e3 * mean(a['surface_to_model_m']['mean'] for a in acc):.1f} / {1e3 * mean(a['surface_to_model_m']['p95'] for a in acc):.1f}",
    ]


def main(paths):
    print("| object | surface | trials | held | held at the 1st drop | no grasp | failed | "
          "volume ratio | model→surface mean / p95 [mm] | surface→model mean / p95 [mm] | "
          "silhouettes only: volume | model→surface | surface→model | view scale | s / trial |")
    print("|" + "---|" * 15)
    for path in paths:
        records = [json.loads(line) for line in open(path) if line.strip()]
        if not records:
            continue
        n = len(records)
        held = sum(r["held"] for r in records)
        first = sum(r["held"] and r["attempts"] == 1 for r in records)
        no_grasp = Counter(r["reason"] for r in records if r["status"] == "no_grasp")
        failed = Counter(r["reason"] for r in records if r["status"] == "ok" and not r["held"])
        fmt = lambda c: ", ".join(f"{v} {k}" for k, v in sorted(c.items())) or "0"
        cells = [records[0]["object"], records[0]["surface"], str(n), f"{held} ({100.0 * held / n:.0f} %)",
                 f"{first} ({100.0 * first / n:.0f} %)", fmt(no_grasp), fmt(failed)]
        cells += accuracy_cells(records, "model_accuracy")
        cells += accuracy_cells(records, "silhouette_accuracy")
        scales = [r["vision"].get("view_scale", 1.0) for r in records if r.get("vision")]
        cells.append(f"{min(scales):.2f}–{max(scales):.2f}" if scales and max(scales) > min(scales)
                     else (f"{scales[0]:.2f}" if scales else "—"))
        cells.append(f"{mean(r['timing_s']['total'] for r in records):.1f}")
        print("| " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main(sys.argv[1:])
