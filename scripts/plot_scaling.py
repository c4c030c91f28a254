#!/usr/bin/env python3
"""Plots the scaling study (kdtrace bench --scaling CSV) on log-log axes: build
time and trace time per ray against the number of triangles, one line per
system.

    scripts/plot_scaling.py build/scaling.csv docs/scaling.png
"""

import csv
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (after choosing the backend)

LABELS = {"brute": "brute force", "classic": "classic tree (assignment)", "kdtrace": "kdtrace (bench's default tree)",
          "embree": "Embree 3"}
# One colour per system in both panels.
COLOURS = {"brute": "tab:blue", "classic": "tab:orange", "kdtrace": "tab:green", "embree": "tab:red"}


def read(path):
    series = defaultdict(lambda: ([], [], []))
    with open(path) as f:
        for row in csv.DictReader(f):
            triangles, build, per_ray = series[row["system"]]
            triangles.append(int(row["triangles"]))
            build.append(float(row["build_seconds"]))
            per_ray.append(float(row["trace_seconds_per_ray"]) * 1e9)
    return series


def main():
    if len(sys.argv) != 4:
        sys.exit("usage: plot_scaling.py SCALING.csv OUT.png 'CPU name'")
    series = read(sys.argv[1])
    figure, (trace_axes, build_axes) = plt.subplots(1, 2, figsize=(11, 4.5))
    for system, (triangles, build, per_ray) in series.items():
        style = {"marker": "o", "label": LABELS.get(system, system), "color": COLOURS.get(system)}
        trace_axes.plot(triangles, per_ray, **style)
        if system != "brute":
            build_axes.plot(triangles, build, **style)
    trace_axes.set(xscale="log", yscale="log", xlabel="triangles", ylabel="trace time per ray (ns)",
                   title="Tracing (primary and shadow rays, 1 thread)")
    build_axes.set(xscale="log", yscale="log", xlabel="triangles", ylabel="build time (s)",
                   title="Building (1 thread)")
    for axes in (trace_axes, build_axes):
        axes.grid(True, which="both", alpha=0.3)
        axes.legend()
    figure.suptitle("Teapot tessellations, course camera, 256 x 256; " + sys.argv[3])
    figure.tight_layout()
    figure.savefig(sys.argv[2], dpi=100)


if __name__ == "__main__":
    main()
