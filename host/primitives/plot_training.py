#!/usr/bin/env python3
"""Plots of `walkreach train --plots DIR`: Fig. 4 (Q against the number of sources,
anechoic vs PCA) and Fig. 5 (the learned sources). Reads the CSV files the trainer wrote."""
import csv
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

d = sys.argv[1]
rows = list(csv.DictReader(open(f"{d}/q_vs_sources.csv")))
pca = list(csv.DictReader(open(f"{d}/q_pca_curve.csv")))
fig, axes = plt.subplots(1, 3, figsize=(12, 3.6), sharey=True)
for a, ax in zip((1, 2, 3), axes):
    r = [x for x in rows if int(x["action"]) == a]
    p = [x for x in pca if int(x["action"]) == a]
    ax.plot([int(x["components"]) for x in p], [float(x["q_pca"]) for x in p], "g.-", label="PCA (joint space)")
    ax.plot([int(x["total_sources"]) for x in r], [float(x["q_anechoic"]) for x in r], "bo-",
            label="anechoic, shared delays")
    for x in r:
        ax.annotate(x["config"], (int(x["total_sources"]), float(x["q_anechoic"])), fontsize=7)
    ax.axhline(1.0, color="k", lw=0.5)
    ax.set_title(f"action {a}")
    ax.set_xlabel("number of sources (incl. s0)")
axes[0].set_ylabel("approximation quality Q")
axes[0].legend(fontsize=7)
fig.tight_layout()
fig.savefig(f"{d}/q_vs_sources.png", dpi=110)

s = list(csv.DictReader(open(f"{d}/sources.csv")))
keys = [k for k in s[0].keys() if k != "t_s"]
fig, ax = plt.subplots(figsize=(7, 3.6))
t = [float(x["t_s"]) for x in s]
for k in keys:
    ax.plot(t, [float(x[k]) for x in s], "k--" if k == "s0" else "-", label=k)
ax.set_xlabel("time within the action [s]")
ax.set_title("learned sources (Fig. 5) and the fixed non-periodic source s0")
ax.legend(fontsize=7, ncol=4)
fig.tight_layout()
fig.savefig(f"{d}/sources.png", dpi=110)
