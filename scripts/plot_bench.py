#!/usr/bin/env python3
"""Plots bench_plan's CSV: median planning time against the number of arms, one panel per
family of rows (planar chains, fenced FANUC rows), SSG and the centralised baseline side
by side (log scale)."""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

FAMILIES = (("chain_", "planar 3-DOF arms in a row, free space"),
            ("fenced_row_", "FANUC arms in a row, fenced, handing through windows"))
PLANNERS = (("ssg", "o-"), ("centralized", "s--"), ("centralized-discrete", "^:"))


def main(csv_path, png_path):
    all_rows = list(csv.DictReader(open(csv_path)))
    families = [(prefix, label, [r for r in all_rows if r["scene"].startswith(prefix)]) for prefix, label in FAMILIES]
    families = [f for f in families if f[2]]
    if not families:
        print(f"plot_bench: no rows of arms in {csv_path}", file=sys.stderr)
        return 1
    fig, axes = plt.subplots(1, len(families), figsize=(6 * len(families), 4.5), squeeze=False)
    for ax, (_, label, rows) in zip(axes[0], families):
        for planner, style in PLANNERS:
            pts = sorted((int(r["arms"]), float(r["median_ms"]), float(r["success"]))
                         for r in rows if r["planner"] == planner)
            if not pts:
                continue
            ax.plot([p[0] for p in pts], [p[1] for p in pts], style, label=planner)
            for n, t, ok in pts:
                if ok < 1.0:
                    ax.annotate(f"{ok:.0%}", (n, t), textcoords="offset points", xytext=(4, 4), fontsize=8)
        ax.set_yscale("log")
        ax.set_xlabel(label)
        ax.set_ylabel("median planning time [ms]")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend()
    fig.suptitle("Handoff planning along a row of arms (a point's label: its success rate, where below 100 %)")
    fig.tight_layout()
    fig.savefig(png_path, dpi=100)
    print(f"wrote {png_path}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], sys.argv[2]))
