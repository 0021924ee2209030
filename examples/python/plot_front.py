#!/usr/bin/env python3
"""Plots the Pareto front recorded in a study folder (railopt run STUDY --out DIR).

Reads the recorded cases (railopt.read_cases), keeps the feasible designs no
other design dominates in the study's objectives, prints them, and plots the
first two objectives with matplotlib into DIR/front.png. Without matplotlib
(Debian: python3-matplotlib) it prints the front and skips the plot.

    PYTHONPATH=build/python python3 examples/python/plot_front.py runs/main-job
"""
import argparse
import json
import os
import sys

import numpy as np

import railopt


def objective_names(directory):
    """The objectives' metric names, from the study's own --json document in DIR."""
    for name in sorted(os.listdir(directory)):
        if name.endswith(".json"):
            with open(os.path.join(directory, name)) as file:
                summary = json.load(file).get("summary", {})
            if "objectives" in summary:
                return summary["objectives"]
    return None


def front(cases):
    """Feasible, evaluated cases that no other such case dominates."""
    feasible = [c for c in cases if c["status"] == "ok" and c.get("objectives")
                and all(g <= 0.0 for g in c["constraints"])]
    points = np.array([c["objectives"] for c in feasible])
    keep = []
    for i, p in enumerate(points):
        dominated = np.any(np.all(points <= p, axis=1) & np.any(points < p, axis=1))
        if not dominated:
            keep.append(feasible[i])
    return sorted(keep, key=lambda c: c["objectives"][0])


def plot(designs, names, path):
    try:
        import matplotlib
    except ImportError:
        print("matplotlib is not installed: no plot (Debian: python3-matplotlib)")
        return False
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    x = [c["objectives"][0] for c in designs]
    y = [c["objectives"][1] for c in designs]
    figure, axes = plt.subplots(figsize=(6, 4.5))
    axes.plot(x, y, "o-", markersize=4)
    axes.set_xlabel(names[0])
    axes.set_ylabel(names[1])
    axes.set_title(f"Pareto front, {len(designs)} designs")
    axes.grid(True, alpha=0.3)
    figure.tight_layout()
    figure.savefig(path, dpi=120)
    return True


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("directory", help="a Pareto study's output folder")
    parser.add_argument("--png", help="where to write the plot (default DIR/front.png)")
    args = parser.parse_args()
    designs = front(railopt.read_cases(args.directory, frame=False))
    if not designs:
        print(f"{args.directory}: no feasible design with objectives recorded")
        return 1
    count = len(designs[0]["objectives"])
    names = objective_names(args.directory) or [f"objective {i + 1}" for i in range(count)]
    for c in designs:
        values = ", ".join(f"{n} {v:.5g}" for n, v in zip(names, c["objectives"]))
        print(f"case {c['id']}: {values}")
    path = args.png or os.path.join(args.directory, "front.png")
    if count >= 2 and plot(designs, names, path):
        print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
