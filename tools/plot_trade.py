#!/usr/bin/python3
"""The speed/accuracy trade of a pg_evaluate run, as PNG and SVG (matplotlib).

    python3 tools/plot_trade.py DIR/results.csv [--out DIR]

For every scene in the results: relMSE against total time (training included), log-log, one
curve per configuration through its budgets (means over seeds), the Pareto front (the points no
other point beats in both time and error) ringed and joined by a dashed line. Time budgets are
plotted when the scene has any, else spp budgets. Writes trade-<scene>.png and .svg next to the
results (or into --out). Debian: python3-matplotlib (bash tools/setup.sh evaluate installs it).
"""
import argparse
import csv
import math
import os
import sys
from collections import defaultdict


def read_summaries(path):
    """Means over seeds per (scene, configuration, mode, budget)."""
    groups = defaultdict(list)
    with open(path, newline="") as file:
        for row in csv.DictReader(file):
            key = (row["scene"], row["configuration"], row["mode"], float(row["budget"]))
            groups[key].append((float(row["total_s"]), float(row["relmse"])))
    summaries = []
    for (scene, configuration, mode, budget), runs in groups.items():
        time = sum(t for t, _ in runs) / len(runs)
        error = sum(e for _, e in runs) / len(runs)
        summaries.append(dict(scene=scene, configuration=configuration, mode=mode,
                              budget=budget, time=time, error=error))
    return summaries


def pareto_front(points):
    """Indices of the points no other point beats in time and error, by time."""
    order = sorted(range(len(points)), key=lambda i: (points[i][0], points[i][1]))
    front, best = [], math.inf
    for i in order:
        if points[i][1] < best:
            front.append(i)
            best = points[i][1]
    return front


def scene_stem(scene):
    return "builtin" if scene == "builtin" else os.path.splitext(os.path.basename(scene))[0]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("results")
    parser.add_argument("--out", default=None)
    args = parser.parse_args()
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        sys.exit("plot_trade.py: matplotlib is missing: apt-get install python3-matplotlib "
                 "(or bash tools/setup.sh evaluate)")
    out = args.out or os.path.dirname(os.path.abspath(args.results))
    summaries = read_summaries(args.results)
    if not summaries:
        sys.exit(f"plot_trade.py: {args.results}: no results")
    for scene in sorted({s["scene"] for s in summaries}):
        rows = [s for s in summaries if s["scene"] == scene]
        mode = "time" if any(s["mode"] == "time" for s in rows) else "spp"
        rows = [s for s in rows if s["mode"] == mode and s["time"] > 0 and s["error"] > 0]
        figure, axes = plt.subplots(figsize=(9, 6))
        for configuration in dict.fromkeys(s["configuration"] for s in rows):
            curve = sorted((s for s in rows if s["configuration"] == configuration),
                           key=lambda s: s["time"])
            axes.plot([s["time"] for s in curve], [s["error"] for s in curve], "o-",
                      label=configuration, markersize=4)
        points = [(s["time"], s["error"]) for s in rows]
        front = [points[i] for i in pareto_front(points)]
        axes.plot([p[0] for p in front], [p[1] for p in front], "k--", linewidth=1)
        axes.scatter([p[0] for p in front], [p[1] for p in front], s=120, facecolors="none",
                     edgecolors="black", label="Pareto front")
        axes.set_xscale("log")
        axes.set_yscale("log")
        axes.set_xlabel("total time (s, training included)")
        axes.set_ylabel("relMSE")
        axes.set_title(f"{scene}: equal {'time' if mode == 'time' else 'spp'}")
        axes.grid(True, which="both", alpha=0.3)
        axes.legend(fontsize=8, loc="center left", bbox_to_anchor=(1.0, 0.5))
        figure.tight_layout()
        for extension in ("png", "svg"):
            path = os.path.join(out, f"trade-{scene_stem(scene)}.{extension}")
            figure.savefig(path, dpi=120)
            print(f"plot_trade.py: wrote {path}")
        plt.close(figure)


if __name__ == "__main__":
    main()
