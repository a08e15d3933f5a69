#!/usr/bin/env python3
"""Plots of `walkreach train --plots DIR`: Fig. 4 (Q against the number of sources,
anechoic vs PCA) and Fig. 5 (the learned sources). Reads the CSV files the trainer wrote."""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
import plotting  # noqa: E402
from plotting import plt  # noqa: E402

d = sys.argv[1]
q = plotting.read_columns(f"{d}/q_vs_sources.csv")
pca = plotting.read_columns(f"{d}/q_pca_curve.csv")
fig, axes = plt.subplots(1, 3, figsize=(12, 3.6), sharey=True)
for a, ax in zip((1, 2, 3), axes):
    r = q["action"] == a
    p = pca["action"] == a
    ax.plot(pca["components"][p], pca["q_pca"][p], "g.-", label="PCA (joint space)")
    ax.plot(q["total_sources"][r], q["q_anechoic"][r], "bo-", label="anechoic, shared delays")
    for i in [i for i in range(len(r)) if r[i]]:
        ax.annotate(q["config"][i], (q["total_sources"][i], q["q_anechoic"][i]), fontsize=7)
    ax.axhline(1.0, color="k", lw=0.5)
    ax.set_title(f"action {a}")
    ax.set_xlabel("number of sources (incl. s0)")
axes[0].set_ylabel("approximation quality Q")
axes[0].legend(fontsize=7)
plotting.save(fig, f"{d}/q_vs_sources.png", dpi=110)

header, rows = plotting.read_csv(f"{d}/sources.csv")
fig, ax = plt.subplots(figsize=(7, 3.6))
for i, k in enumerate(header[1:], start=1):
    ax.plot(rows[:, 0], rows[:, i], "k--" if k == "s0" else "-", label=k)
ax.set_xlabel("time within the action [s]")
ax.set_title("learned sources (Fig. 5) and the fixed non-periodic source s0")
ax.legend(fontsize=7, ncol=4)
plotting.save(fig, f"{d}/sources.png", dpi=110)
