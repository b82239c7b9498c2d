#!/usr/bin/python3
"""The rigid-cluster figure of docs/teaching.md from staged runs (presets/teach-jamming.json):
the largest rigid cluster's share of the free disks against J, one curve per mu_p, beside
L_R / L against L. Each stage of a run (its schedule's J steps) gives one point: the means
over the stage's second half, with the spread of the analyses there as error bars.

    /usr/bin/python3 tools/teaching_figure.py OUT.png RUN_DIR [RUN_DIR ...]

Needs Debian's python3-matplotlib and python3-numpy."""
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def stages(run):
    header, samples, starts = None, [], []
    for line in open(run + "/observables.jsonl"):
        j = json.loads(line)
        if j["type"] == "header":
            header = j
        elif j["type"] == "sample":
            samples.append(j)
        elif j["type"] == "event" and j.get("event") == "set" and j.get("field") == "J":
            starts.append(j["strain"])
    pre = header["parameters"].get("preshear_strain", 2.0)
    edges = [pre] + starts + [samples[-1]["strain"]]
    mu_p = header["parameters"]["mu_p"]
    points = []
    for a, b in zip(edges[:-1], edges[1:]):
        half = [s for s in samples if a + 0.5 * (b - a) < s["strain"] <= b]
        def col(k):
            return np.array([s[k] for s in half if s.get(k) is not None], dtype=float)
        share = col("rigid_largest_share")
        L, LR, J = col("L"), col("L_R"), col("J")
        if len(share) == 0 or len(L) == 0:
            continue
        points.append(dict(mu_p=mu_p, J=J.mean(), share=share.mean(), share_sd=share.std(),
                           L=L.mean(), ratio=(LR / L).mean(), ratio_sd=(LR / L).std(),
                           z=col("z").mean(), phi=col("phi").mean()))
    return mu_p, points


def main():
    out, runs = sys.argv[1], sys.argv[2:]
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 4.2), dpi=150)
    colours = ["#0072B2", "#D55E00", "#009E73", "#CC79A7", "#000000"]
    print("| mu_p | J | phi | z | largest rigid cluster | L | L_R / L |")
    print("|---|---|---|---|---|---|---|")
    for k, run in enumerate(runs):
        mu_p, pts = stages(run)
        c = colours[k % len(colours)]
        J = [p["J"] for p in pts]
        ax1.errorbar(J, [100 * p["share"] for p in pts], yerr=[100 * p["share_sd"] for p in pts],
                     marker="o", color=c, capsize=3, label=f"$\\mu_p$ = {mu_p:g}")
        ax2.errorbar([p["L"] for p in pts], [p["ratio"] for p in pts],
                     yerr=[p["ratio_sd"] for p in pts], marker="o", color=c, capsize=3,
                     label=f"$\\mu_p$ = {mu_p:g}")
        for p in pts:
            print(f"| {mu_p:g} | {p['J']:.2g} | {p['phi']:.3f} | {p['z']:.2f} | "
                  f"{100 * p['share']:.1f} % | {p['L']:.2f} | {p['ratio']:.3f} |")
    ax1.set_xscale("log")
    ax1.set_xlabel("$J$ (measured)")
    ax1.set_ylabel("largest rigid cluster (% of free disks)")
    ax1.set_title("rigid clusters on the approach to jamming")
    ax2.set_xscale("log")
    ax2.set_yscale("log")
    ax2.set_xlabel("$L$ (velocity fluctuations)")
    ax2.set_ylabel("$L_R / L$")
    ax2.set_title("rotational fluctuations")
    for ax in (ax1, ax2):
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(frameon=False)
    fig.tight_layout()
    fig.savefig(out)


if __name__ == "__main__":
    main()
