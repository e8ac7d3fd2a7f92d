#!/usr/bin/env python3
"""Plots bench_plan's CSV: median planning time against the number of arms, one panel per
family of rows (planar chains, fenced FANUC rows), SSG and the centralised baselines side
by side (log scale), at the run's time limit per motion (its first row's); and, when the
fenced rows ran at more than one time limit, their success against the number of arms at
each."""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

FAMILIES = (("chain_", "planar 3-DOF arms in a row, free space"),
            ("fenced_row_", "FANUC arms in a row, fenced, handing through windows"))
PLANNERS = (("ssg", "o-"), ("centralized", "s--"), ("centralized-discrete", "^:"), ("centralized-plain", "v:"),
            ("centralized-sampled", "d-."))
# One colour per planner in every panel.
COLOURS = {"ssg": "tab:blue", "centralized": "tab:orange", "centralized-discrete": "tab:green",
           "centralized-plain": "tab:purple", "centralized-sampled": "tab:red"}
FENCED = "fenced_row_"


def time_panel(ax, label, rows):
    for planner, style in PLANNERS:
        pts = sorted((int(r["arms"]), float(r["median_ms"]), float(r["success"]))
                     for r in rows if r["planner"] == planner)
        if not pts:
            continue
        ax.plot([p[0] for p in pts], [p[1] for p in pts], style, color=COLOURS[planner], label=planner)
        for n, t, ok in pts:
            if ok < 1.0:
                ax.annotate(f"{ok:.0%}", (n, t), textcoords="offset points", xytext=(4, 4), fontsize=8)
    ax.set_yscale("log")
    ax.set_xlabel(label)
    ax.set_ylabel("median planning time [ms]")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()


def success_panel(ax, rows, limits):
    # Colour and marker by planner, line and marker size by time limit (largest first), so
    # that lines which coincide still show their markers nested.
    lines = ("-", "--", ":", "-.")
    for planner, style in PLANNERS:
        for k, limit in enumerate(limits):
            pts = sorted((int(r["arms"]), 100.0 * float(r["success"]))
                         for r in rows if r["planner"] == planner and float(r["time_limit_s"]) == limit)
            if pts:
                ax.plot([p[0] for p in pts], [p[1] for p in pts], marker=style[0], linestyle=lines[k % len(lines)],
                        markersize=max(3, 10 - 3 * k), color=COLOURS[planner], label=f"{planner}, {limit:g} s per motion")
    ax.set_ylim(-5, 105)
    ax.set_xlabel("fenced FANUC rows: number of arms")
    ax.set_ylabel("success [%]")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)


def main(csv_path, png_path):
    all_rows = list(csv.DictReader(open(csv_path)))
    if not all_rows:
        print(f"plot_bench: no rows in {csv_path}", file=sys.stderr)
        return 1
    main_limit = float(all_rows[0]["time_limit_s"])
    families = [(label, [r for r in all_rows if r["scene"].startswith(prefix)
                         and float(r["time_limit_s"]) == main_limit]) for prefix, label in FAMILIES]
    families = [f for f in families if f[1]]
    fenced = [r for r in all_rows if r["scene"].startswith(FENCED)]
    limits = sorted({float(r["time_limit_s"]) for r in fenced}, reverse=True)
    panels = len(families) + (len(limits) > 1)
    if not panels:
        print(f"plot_bench: no rows of arms in {csv_path}", file=sys.stderr)
        return 1
    fig, axes = plt.subplots(1, panels, figsize=(6 * panels, 4.5), squeeze=False)
    for ax, (label, rows) in zip(axes[0], families):
        time_panel(ax, label, rows)
    if len(limits) > 1:
        success_panel(axes[0][-1], fenced, limits)
    fig.suptitle(f"Handoff planning along a row of arms, {main_limit:g} s per motion "
                 "(a point's label: its success rate, where below 100 %)")
    fig.tight_layout()
    fig.savefig(png_path, dpi=100)
    print(f"wrote {png_path}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], sys.argv[2]))
