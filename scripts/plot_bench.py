#!/usr/bin/env python3
"""Plots bench_plan's CSV: median planning time against the number of arms for the
planar chains, SSG and the centralised baseline side by side (log scale)."""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(csv_path, png_path):
    rows = [r for r in csv.DictReader(open(csv_path)) if r["scene"].startswith("chain_")]
    if not rows:
        print(f"plot_bench: no chain rows in {csv_path}", file=sys.stderr)
        return 1
    fig, ax = plt.subplots(figsize=(6, 4))
    for planner, style in (("ssg", "o-"), ("centralized", "s--"), ("centralized-discrete", "^:")):
        pts = sorted((int(r["arms"]), float(r["median_ms"]), float(r["success"])) for r in rows if r["planner"] == planner)
        if not pts:
            continue
        ax.plot([p[0] for p in pts], [p[1] for p in pts], style, label=planner)
        for n, t, ok in pts:
            if ok < 1.0:
                ax.annotate(f"{ok:.0%}", (n, t), textcoords="offset points", xytext=(4, 4), fontsize=8)
    ax.set_yscale("log")
    ax.set_xlabel("planar 3-DOF arms in the row")
    ax.set_ylabel("median planning time [ms] (success % where < 100)")
    ax.set_title("Handoff planning along a row of arms")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(png_path, dpi=100)
    print(f"wrote {png_path}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], sys.argv[2]))
