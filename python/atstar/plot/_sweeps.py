"""A sweep's pictures: max |Δγ| per planner, the share of runs with a contact, the CDF of |Δγ|."""

from __future__ import annotations

import os
from collections.abc import Sequence
from typing import Any

import numpy as np

from . import _base
from ._base import PLANNER_COLORS

#: Line styles and markers of the sweep's CDF curves, by the planner's place in the plot.
CDF_LINESTYLES = ["-", "--", "-.", ":"]
CDF_MARKERS = ["o", "s", "^", "D", "v", "P", "X", "*", "h", "<", ">"]


def _empty_note(ax: Any, text: str) -> None:
    ax.text(0.5, 0.5, text, transform=ax.transAxes, ha="center", va="center", fontsize=10, color="0.3",
            bbox={"boxstyle": "round", "facecolor": "0.95", "edgecolor": "0.7"})


def save_sweep_plots(out_dir: str, rows: Sequence[dict[str, Any]]) -> list[str]:
    """Box plots of max |Δγ| per planner, collision rate bars, and the CDF of |Δγ| per cycle."""
    plt = _base.pyplot()
    planners = sorted({r["planner"] for r in rows}, key=lambda p: list(PLANNER_COLORS).index(p)
                      if p in PLANNER_COLORS else 99)
    runs = {p: sum(r["planner"] == p for r in rows) for p in planners}
    per = f"{min(runs.values())} runs per planner" if len(set(runs.values())) == 1 else "runs per planner differ"
    written = []
    fig, ax = plt.subplots(figsize=(7, 4), dpi=120)
    data = [[r["max_heading_change_deg"] for r in rows if r["planner"] == p and r["max_heading_change_deg"] is not None]
            for p in planners]
    if any(data):
        ax.boxplot([d if d else [np.nan] for d in data], tick_labels=planners, showfliers=True)
    else:
        ax.set_xticks(range(1, len(planners) + 1), planners)
        _empty_note(ax, "no run had a heading change to measure")
    ax.set_ylabel("max |Δγ| per run (deg)")
    ax.set_title(f"largest heading change per run ({per})")
    ax.tick_params(axis="x", labelrotation=30)
    ax.grid(alpha=0.3, axis="y")
    written.append(_base.finish(fig, os.path.join(out_dir, "box_max_heading.png")))

    fig, ax = plt.subplots(figsize=(7, 3.6), dpi=120)
    # every contact counts (ALGORITHM.md §11); the at-fault label only splits the bar
    hits = [sum((r.get("collisions_at_fault") or 0) > 0 for r in rows if r["planner"] == p) for p in planners]
    contact = [sum((r.get("collisions") or 0) > 0 for r in rows if r["planner"] == p) for p in planners]
    rates = [h / max(runs[p], 1) for h, p in zip(hits, planners)]
    extra = [(c - h) / max(runs[p], 1) for c, h, p in zip(contact, hits, planners)]
    ax.bar(planners, rates, color=[PLANNER_COLORS.get(p, "0.5") for p in planners],
           label="with an at-fault contact")
    bars = ax.bar(planners, extra, bottom=rates, color="0.85", edgecolor="0.6",
                  label="other contacts only (standing, or hit by a walker)")
    ax.bar_label(bars, labels=[f"{c} / {runs[p]}" for c, p in zip(contact, planners)], fontsize=8, padding=2)
    ax.tick_params(axis="x", labelrotation=30)
    ax.set_ylabel("runs with a contact")
    ax.set_ylim(0, max(0.05, max(r + e for r, e in zip(rates, extra)) * 1.25))
    ax.set_title(f"share of runs with any contact ({per})")
    ax.legend(fontsize=8, loc="upper left")
    if not any(contact):
        _empty_note(ax, "no run collided with any planner")
    ax.grid(alpha=0.3, axis="y")
    written.append(_base.finish(fig, os.path.join(out_dir, "collision_rate.png")))

    fig, ax = plt.subplots(figsize=(7, 4), dpi=120)
    edges = np.arange(0.0, 182.0, 2.0)
    drawn = False
    # curves of different planners often coincide (atstar and homotopy): each its own line style and
    # marker (spaced evenly along the curve as drawn, staggered per planner), atstar drawn last and widest,
    # so every curve shows; the legend keeps the planners' order
    for i, p in enumerate(sorted(planners, key=lambda name: name == "atstar")):
        hists = [np.array(r["dgamma_hist"].split(), dtype=float) for r in rows if r["planner"] == p]
        hist = np.sum(hists, axis=0) if hists else np.zeros(len(edges) - 1)
        if hist.sum() == 0:
            continue
        k = planners.index(p)
        ax.step(edges[1:], np.cumsum(hist) / hist.sum(), where="post", label=p, color=PLANNER_COLORS.get(p),
                linestyle=CDF_LINESTYLES[k % len(CDF_LINESTYLES)], marker=CDF_MARKERS[k % len(CDF_MARKERS)],
                markevery=(0.015 * k, 0.1), markersize=5, markerfacecolor="none",
                linewidth=2.4 if p == "atstar" else 1.4, zorder=3 + i)
        drawn = True
    ax.set_xscale("symlog", linthresh=10)
    ax.set_xlabel("|Δγ| per cycle (deg)")
    ax.set_ylabel("fraction of cycles ≤")
    ax.set_title("heading change per cycle, all runs (CDF)")
    if drawn:
        handles, labels = ax.get_legend_handles_labels()
        order = sorted(range(len(labels)), key=lambda i: planners.index(labels[i]))
        ax.legend([handles[i] for i in order], [labels[i] for i in order], fontsize=8, loc="lower right")
    else:
        _empty_note(ax, "no cycle had a heading change to measure")
    ax.grid(alpha=0.3)
    written.append(_base.finish(fig, os.path.join(out_dir, "cdf_dgamma.png")))
    return written
