"""The figures of a sweep, one function per PNG, each drawn from the points of DIR/sweep.csv
(see docs/figures.md for what each shows and the study's figure it mirrors). A figure the
sweep cannot support raises Skip with the reason; the others are still drawn."""
import numpy as np

import plot_style as ps
from sweep_fits import SLIDING_GROUP, VISCOUS_GROUP, groups, key, ratio_err
from sweep_table import FRICTIONLESS, ROLLING, SLIDING, by_mu_p

J_LABEL = "viscous number $J = \\eta_0 \\dot\\gamma / p$"


class Skip(Exception):
    """The sweep lacks what this figure needs (the message says what)."""


class Sweep:
    """What every figure draws from: the finished points (steady or not, with their regime),
    the fits of the steady ones, one style per mu_p."""

    def __init__(self, points, fits):
        self.points = points
        self.fits = fits
        self.mu_ps = sorted(float(m) for m in points["mu_p"].unique())
        self.styles = ps.mu_p_styles(self.mu_ps)
        self.any_unsteady = bool((~points["steady"]).any())

    def curves(self, frictional_only=False):
        """(mu_p, rows sorted by J, colour, marker) per mu_p."""
        for m, rows in by_mu_p(self.points):
            if frictional_only and m == 0:
                continue
            colour, marker = self.styles[m]
            yield m, rows, colour, marker

    def fit(self, mu_p, name):
        return self.fits["per_mu_p"].get(key(mu_p), {}).get(name)


def _need_two_j(sweep):
    if all(len(rows) < 2 for _, rows in by_mu_p(sweep.points)):
        raise Skip("every mu_p has a single J: nothing to draw against J")


def _need_two_mu_p(sweep, positive=True):
    mus = [m for m in sweep.mu_ps if m > 0 or not positive]
    if len(mus) < 2:
        raise Skip(f"needs at least two mu_p{' > 0' if positive else ''} "
                   f"(this sweep's mu_p: {', '.join(f'{m:g}' for m in sweep.mu_ps)})")


def _median_point(x, y):
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    keep = np.isfinite(x) & np.isfinite(y) & (x > 0) & (y > 0)
    if not keep.any():
        return None
    k = np.flatnonzero(keep)[np.argsort(x[keep])][keep.sum() // 2]
    return x[k], y[k]


def _fmt_exp(fit):
    return "—" if not fit else f"{fit['exponent']:.3f} ± {fit['exponent_err']:.1g}"


def _finish_log_log(fig, ax, sweep, path, xlabel, ylabel, title):
    """Both axes logarithmic, the labels and title, the note on unsteady points, the file."""
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ps.note_unsteady(ax, sweep.any_unsteady)
    ps.finish(fig, [ax], path)


def phase_diagram(sweep, path):
    """J_c(mu_p) where D_cont / D_visc = 1, every point coloured by its regime (PRE 95 012605
    Fig. 1)."""
    _need_two_mu_p(sweep)
    fig, (ax,) = ps.figure(width=5.6, height=4.4)
    pts = sweep.points[sweep.points["mu_p"] > 0]
    for regime, colour in ps.REGIME_COLOURS.items():
        sel = pts[pts["regime"] == regime]
        for steady, face in ((True, colour), (False, "none")):
            s = sel[sel["steady"] == steady]
            if len(s):
                ax.scatter(s["mu_p"], s["J"], s=28, marker="o", facecolors=face,
                           edgecolors=colour, label=regime if steady else None, zorder=3)
    unknown = pts[pts["regime"].isna()]
    if len(unknown):
        ax.scatter(unknown["mu_p"], unknown["J"], s=20, marker="x", color="0.5",
                   label="no $D_{cont}/D_{visc}$", zorder=3)
    jc = sorted((float(m), j) for m, j in sweep.fits["J_c"].items() if float(m) > 0 and j)
    if jc:
        ax.plot([m for m, _ in jc], [j for _, j in jc], "k-", marker="s", ms=5, lw=1.5,
                label="$J_c$: $D_{cont}/D_{visc} = 1$", zorder=4)
        m0, j0 = jc[0]
        ax.plot([m0 / 3, m0 * 3], [j0 / 9, j0 * 9], "k--", lw=0.9, label="slope 2")
        mp, jp = max(jc, key=lambda t: t[1])
        ax.text(mp, np.sqrt(jp * pts["J"].min()), SLIDING, ha="center", va="center",
                color=ps.REGIME_COLOURS[SLIDING], fontsize=10, weight="bold")
    else:
        ax.text(0.5, 0.5, "$D_{cont}/D_{visc}$ does not cross 1 in this sweep",
                transform=ax.transAxes, ha="center", color="0.3")
    ax.text(0.03, 0.96, FRICTIONLESS, transform=ax.transAxes, ha="left", va="top",
            color=ps.REGIME_COLOURS[FRICTIONLESS], fontsize=10, weight="bold")
    ax.text(0.97, 0.96, ROLLING, transform=ax.transAxes, ha="right", va="top",
            color=ps.REGIME_COLOURS[ROLLING], fontsize=10, weight="bold")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("particle friction coefficient $\\mu_p$")
    ax.set_ylabel(J_LABEL)
    ax.set_title("regimes of dissipation")
    ax.set_ylim(top=pts["J"].max() * 8)
    if (sweep.points["mu_p"] == 0).any():
        ax.text(0.99, 0.01, "$\\mu_p = 0$ not shown (log axis)", transform=ax.transAxes,
                ha="right", va="bottom", fontsize=7, color="0.4")
    ax.legend(frameon=False, loc="upper center", bbox_to_anchor=(0.5, -0.14), ncol=3, fontsize=7)
    ps.finish(fig, [ax], path, legend=False)


def dissipation_ratio(sweep, path):
    """D_cont / D_visc against mu_p at several imposed J (PRE 95 012605 Fig. 2)."""
    _need_two_mu_p(sweep)
    pts = sweep.points[sweep.points["mu_p"] > 0]
    # The imposed J values that at least two mu_p share: a curve against mu_p needs two points.
    shared = pts.groupby("J_set")["mu_p"].nunique()
    js = sorted(shared[shared >= 2].index, reverse=True)
    if not js:
        raise Skip("no imposed J is shared by two mu_p > 0")
    if len(js) > 6:  # six J spread over the range keep the figure readable
        js = [js[k] for k in np.unique(np.linspace(0, len(js) - 1, 6).round().astype(int))]
    cmap = ps.plt.get_cmap("viridis")
    fig, (ax,) = ps.figure(width=5.2)
    for k, j in enumerate(js):
        rows = pts[pts["J_set"] == j].sort_values("mu_p")
        ps.series(ax, rows["mu_p"], rows["cont_visc_ratio"], rows["cont_visc_ratio_err"],
                  steady=rows["steady"], colour=cmap(0.9 * k / max(len(js) - 1, 1)),
                  marker=ps.MARKERS[k % len(ps.MARKERS)], label=f"$J = {ps.power_of_ten(j)}$")
    ax.axhline(1, color="0.3", lw=0.9, ls=":")
    ax.text(0.01, 1, "$D_{cont} = D_{visc}$", transform=ax.get_yaxis_transform(), va="bottom",
            fontsize=8, color="0.3")
    _finish_log_log(fig, ax, sweep, path, "particle friction coefficient $\\mu_p$",
                    "$D_{cont} / D_{visc}$", "contact against viscous dissipation")


def roll_slid_ratio(sweep, path):
    """D_roll / D_slid against J per mu_p (PRE 95 012605: D_roll <~ D_slid everywhere)."""
    _need_two_j(sweep)
    fig, (ax,) = ps.figure()
    drawn = False
    for m, rows, c, mk in sweep.curves(frictional_only=True):
        r = rows["roll_slid_ratio"]
        if (np.isfinite(r) & (r > 0)).sum() == 0:
            continue
        ps.series(ax, rows["J"], r, rows["roll_slid_ratio_err"], rows["J_err"], rows["steady"],
                  c, mk, ps.mu_p_label(m))
        drawn = True
    if not drawn:
        ps.plt.close(fig)
        raise Skip("no point with mu_p > 0 has a positive D_roll / D_slid")
    ax.axhline(1, color="0.3", lw=0.9, ls=":")
    _finish_log_log(fig, ax, sweep, path, J_LABEL, "$D_{roll} / D_{slid}$",
                    "dissipation at rolling against sliding contacts")


def _group_guide(ax, sweep, group, value, slope, text):
    """A guide slope through the median steady point of `group` (all mu_p together)."""
    rows = sweep.points[sweep.points["steady"]]
    rows = groups(rows)[group] if len(rows) else rows
    if len(rows) < 2:
        return
    y = value(rows)
    anchor = _median_point(rows["J"], y)
    if anchor:
        ax_range = (rows["J"].min(), rows["J"].max())
        ps.guide(ax, slope, ax_range, (anchor[0], anchor[1] * 1.6), text)


def L_vs_J(sweep, path):
    """L = dV / (gamma_dot D) against J per mu_p, guides J^-1/2 (Frictionless, Rolling) and
    J^-1/3 (Frictional Sliding) (PRE 95 012605 Fig. 3)."""
    _need_two_j(sweep)
    fig, (ax,) = ps.figure(width=5.2)
    for m, rows, c, mk in sweep.curves():
        ps.series(ax, rows["J"], rows["L"], rows["L_err"], rows["J_err"], rows["steady"], c, mk,
                  ps.mu_p_label(m))
    _group_guide(ax, sweep, VISCOUS_GROUP, lambda r: r["L"], -0.5, "$J^{-1/2}$")
    _group_guide(ax, sweep, SLIDING_GROUP, lambda r: r["L"], -1 / 3, "$J^{-1/3}$ (sliding)")
    _finish_log_log(fig, ax, sweep, path, J_LABEL, "$\\mathcal{L} = \\delta V / (\\dot\\gamma D)$",
                    "non-affine velocity fluctuations")


def _nearest_mu_p(sweep, target):
    mus = [m for m in sweep.mu_ps if m > 0]
    return min(mus, key=lambda m: abs(np.log(m / target))) if mus else None


def chi_vs_J(sweep, path):
    """chi, the fraction of sliding contacts, against J per mu_p > 0, guides J^0.1 (mu_p = 0.3)
    and J^0.13 (mu_p = 0.6) and the Rolling bound chi = 0.03 (PRE 95 012605 Fig. 4)."""
    _need_two_j(sweep)
    if not any(m > 0 for m in sweep.mu_ps):
        raise Skip("chi is 1 by definition at mu_p = 0 and the sweep has no mu_p > 0")
    fig, (ax,) = ps.figure(width=5.2)
    for m, rows, c, mk in sweep.curves(frictional_only=True):
        ps.series(ax, rows["J"], rows["chi"], rows["chi_err"], rows["J_err"], rows["steady"], c,
                  mk, ps.mu_p_label(m))
    for target, slope in ((0.3, 0.1), (0.6, 0.13)):
        m = _nearest_mu_p(sweep, target)
        rows = sweep.points[(sweep.points["mu_p"] == m) & sweep.points["steady"]]
        anchor = _median_point(rows["J"], rows["chi"])
        if anchor and len(rows) > 1:
            ps.guide(ax, slope, (rows["J"].min(), rows["J"].max()),
                     (anchor[0], anchor[1] * (1.5 if slope < 0.12 else 0.65)),
                     f"$J^{{{slope:g}}}$ ($\\mu_p = {target:g}$)")
    ax.axhline(0.03, color="0.3", lw=0.8, ls=":")
    ax.text(0.01, 0.03, "0.03", transform=ax.get_yaxis_transform(), va="bottom", fontsize=7,
            color="0.3")
    _finish_log_log(fig, ax, sweep, path, J_LABEL, "fraction of sliding contacts $\\chi$",
                    "sliding contacts")


def LT_over_L(sweep, path):
    """L_T / L (sliding velocity against non-affine velocity) against J per mu_p > 0, guide
    J^0.3 (Frictional Sliding) (PRE 95 012605 Fig. 3)."""
    _need_two_j(sweep)
    fig, (ax,) = ps.figure()
    for m, rows, c, mk in sweep.curves(frictional_only=True):
        ps.series(ax, rows["J"], rows["L_T"] / rows["L"],
                  ratio_err(rows["L_T"], rows["L_T_err"], rows["L"], rows["L_err"]),
                  rows["J_err"], rows["steady"], c, mk, ps.mu_p_label(m))
    if not ax.lines and not ax.collections:
        ps.plt.close(fig)
        raise Skip("no mu_p > 0 with L_T and L")
    _group_guide(ax, sweep, SLIDING_GROUP, lambda r: r["L_T"] / r["L"], 0.3, "$J^{0.3}$ (sliding)")
    _finish_log_log(fig, ax, sweep, path, J_LABEL, "$\\mathcal{L}_T / \\mathcal{L}$",
                    "sliding velocity against velocity fluctuations")


def LR_over_L(sweep, path):
    """L_R / L against L per mu_p, the study's -> 1 (mu_p = 0) and ~ L^-1/2 (mu_p = 0.3)
    (PRE 95 012605 Fig. 8)."""
    _need_two_j(sweep)
    fig, (ax,) = ps.figure()
    for m, rows, c, mk in sweep.curves():
        ps.series(ax, rows["L"], rows["L_R"] / rows["L"],
                  ratio_err(rows["L_R"], rows["L_R_err"], rows["L"], rows["L_err"]),
                  rows["L_err"], rows["steady"], c, mk, ps.mu_p_label(m))
    m = _nearest_mu_p(sweep, 0.3)
    rows = sweep.points[(sweep.points["mu_p"] == m) & sweep.points["steady"]]
    anchor = _median_point(rows["L"], rows["L_R"] / rows["L"])
    if anchor and len(rows) > 1:
        ps.guide(ax, -0.5, (rows["L"].min(), rows["L"].max()), (anchor[0], anchor[1] * 0.7),
                 "$\\mathcal{L}^{-1/2}$ ($\\mu_p = 0.3$)")
    ax.axhline(1, color="0.3", lw=0.8, ls=":")
    _finish_log_log(fig, ax, sweep, path, "$\\mathcal{L} = \\delta V / (\\dot\\gamma D)$",
                    "$\\mathcal{L}_R / \\mathcal{L}$ (relative velocity of contacting disks)",
                    "relative against non-affine velocity")


def flow_curves(sweep, path):
    """mu(J), phi(J) with the fitted phi_c - a J^gamma_phi, and phi_c - phi against J with the
    fitted exponents printed and the study's slopes 0.30 and 2/3 (PRE 95 012605 Fig. 5)."""
    _need_two_j(sweep)
    fig, (a_mu, a_phi, a_gap) = ps.figure(ncols=3, width=4.4)
    for ax in (a_mu, a_phi, a_gap):
        ax.set_xscale("log")
        ax.set_xlabel(J_LABEL)
    a_gap.set_yscale("log")
    gap_x, gap_y = [], []
    for m, rows, c, mk in sweep.curves():
        ps.series(a_mu, rows["J"], rows["mu"], rows["mu_err"], rows["J_err"], rows["steady"], c,
                  mk, ps.mu_p_label(m))
        ps.series(a_phi, rows["J"], rows["phi"], rows["phi_err"], rows["J_err"], rows["steady"],
                  c, mk, ps.mu_p_label(m), line=False)
        f = sweep.fit(m, "phi_c")
        if not f:
            continue
        jj = np.logspace(np.log10(rows["J"].min()), np.log10(rows["J"].max()), 60)
        a_phi.plot(jj, f["phi_c"] - f["a"] * jj ** f["gamma_phi"], "-", color=c, lw=0.9)
        # The fitted numbers are the legend of this panel: printed beside their own curve.
        g = sweep.fit(m, "gamma_phi") or {}
        text = (f"$\\mu_p = {m:g}$: $\\phi_c = {f['phi_c']:.3f}$, "
                f"$\\gamma_\\phi = {f['gamma_phi']:.3f} \\pm {f['gamma_phi_err']:.1g}$")
        if g.get(SLIDING_GROUP):
            text += f", sliding {_fmt_exp(g[SLIDING_GROUP])}"
        gap = f["phi_c"] - rows["phi"]
        ps.series(a_gap, rows["J"], gap, rows["phi_err"], rows["J_err"], rows["steady"], c, mk,
                  text)
        gap_x += list(rows["J"])
        gap_y += list(gap)
    a_mu.set_ylabel("$\\mu = \\sigma / p$")
    a_phi.set_ylabel("packing fraction $\\phi$")
    a_phi.set_title("lines: $\\phi_c - a J^{\\gamma_\\phi}$ fitted per $\\mu_p$", fontsize=9)
    a_gap.set_ylabel("$\\phi_c - \\phi$ ($\\phi_c$ fitted per $\\mu_p$)")
    anchor = _median_point(gap_x, gap_y)
    if anchor:
        x_range = (min(gap_x), max(gap_x))
        ps.guide(a_gap, 0.30, x_range, (anchor[0], anchor[1] / 2), "slope 0.30")
        ps.guide(a_gap, 2 / 3, x_range, (anchor[0], anchor[1] * 2), "slope 2/3", "-.")
        a_gap.legend(frameon=False, fontsize=6.5, loc="upper center", bbox_to_anchor=(0.5, -0.16))
    else:
        a_gap.text(0.5, 0.5, "$\\phi_c$ not fitted:\nfewer than 4 steady J per $\\mu_p$",
                   transform=a_gap.transAxes, ha="center", va="center", color="0.3")
    a_mu.legend(frameon=False)
    ps.note_unsteady(a_mu, sweep.any_unsteady)
    ps.finish(fig, [a_mu, a_phi, a_gap], path, legend=False)


def boyer(sweep, path):
    """(phi_c - phi) / phi_c against J beside Boyer et al.'s phi_c / phi = 1 + J^1/2, i.e.
    (phi_c - phi) / phi_c = J^1/2 / (1 + J^1/2) (PRE 95 012605 Fig. 6)."""
    _need_two_j(sweep)
    fig, (ax,) = ps.figure()
    fitted = False
    for m, rows, c, mk in sweep.curves():
        f = sweep.fit(m, "phi_c")
        if not f:
            continue
        ps.series(ax, rows["J"], (f["phi_c"] - rows["phi"]) / f["phi_c"],
                  rows["phi_err"] / f["phi_c"], rows["J_err"], rows["steady"], c, mk,
                  ps.mu_p_label(m))
        fitted = True
    if not fitted:
        ps.plt.close(fig)
        raise Skip("no mu_p has phi_c fitted (needs at least 4 steady J)")
    jj = np.logspace(np.log10(sweep.points["J"].min()), np.log10(sweep.points["J"].max()), 80)
    ax.plot(jj, np.sqrt(jj) / (1 + np.sqrt(jj)), "k-", lw=1.3,
            label="Boyer et al.: $\\phi_c/\\phi = 1 + J^{1/2}$")
    _finish_log_log(fig, ax, sweep, path, J_LABEL, "$(\\phi_c - \\phi) / \\phi_c$",
                    "distance to jamming against experiment")


# Every figure of `shearlab figures`, in the order they are drawn.
FIGURES = [
    ("phase_diagram.png", phase_diagram),
    ("dissipation_ratio.png", dissipation_ratio),
    ("roll_slid_ratio.png", roll_slid_ratio),
    ("L_vs_J.png", L_vs_J),
    ("chi_vs_J.png", chi_vs_J),
    ("LT_over_L.png", LT_over_L),
    ("LR_over_L.png", LR_over_L),
    ("flow_curves.png", flow_curves),
    ("boyer.png", boyer),
]
