"""The look shared by every sweep figure: one colour and marker per mu_p, error bars that stay
positive on log axes, hollow markers for points that never met the steady criterion, and guide
slopes drawn through the data."""
import matplotlib

matplotlib.use("Agg")  # files only: no display needed
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

DPI = 200
MARKERS = "osD^vP*Xh<>"
REGIME_COLOURS = {"Frictionless": "#0072B2", "Frictional Sliding": "#D55E00", "Rolling": "#009E73"}

plt.rcParams.update({
    "font.size": 10, "axes.labelsize": 11, "legend.fontsize": 8, "axes.titlesize": 11,
    "xtick.direction": "in", "ytick.direction": "in", "xtick.top": True, "ytick.right": True,
    "savefig.dpi": DPI, "savefig.bbox": "tight",
})


def figure(ncols=1, width=4.8, height=3.8):
    fig, axes = plt.subplots(1, ncols, figsize=(width * ncols, height), dpi=DPI, squeeze=False)
    fig.subplots_adjust(wspace=0.32)
    return fig, list(axes[0])


def mu_p_styles(mu_ps):
    """{mu_p: (colour, marker)}: plasma from small to large friction, by rank (mu_p spans
    decades and includes 0)."""
    cmap = plt.get_cmap("plasma")
    n = max(len(mu_ps) - 1, 1)
    return {m: (cmap(0.85 * k / n), MARKERS[k % len(MARKERS)]) for k, m in enumerate(mu_ps)}


def mu_p_label(mu_p):
    return f"$\\mu_p = {mu_p:g}$"


def power_of_ten(x):
    """3e-4 as mathtext 3 \\times 10^{-4}; 1e-3 as 10^{-3}."""
    exponent = int(np.floor(np.log10(x) + 1e-9))
    mantissa = x / 10.0**exponent
    if abs(mantissa - 1) < 1e-6:
        return f"10^{{{exponent}}}"
    return f"{mantissa:.2g} \\times 10^{{{exponent}}}"


def _log_safe(y, err):
    """Error bars as (lower, upper) that do not cross zero on a log axis."""
    err = np.where(np.isfinite(err), err, 0.0)
    return np.vstack([np.minimum(err, 0.95 * np.abs(y)), err])


def series(ax, x, y, yerr=None, xerr=None, steady=None, colour="k", marker="o", label=None,
           line=True):
    """Points with error bars; those with steady == False hollow (never used in fits)."""
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    keep = np.isfinite(x) & np.isfinite(y) & (x > 0) & (y > 0)
    steady = np.ones(len(x), dtype=bool) if steady is None else np.asarray(steady, dtype=bool)
    ye = np.zeros(len(x)) if yerr is None else np.asarray(yerr, dtype=float)
    xe = np.zeros(len(x)) if xerr is None else np.asarray(xerr, dtype=float)
    order = np.argsort(x)
    k = order[keep[order]]
    if line and len(k) > 1:
        ax.plot(x[k], y[k], "-", color=colour, lw=0.8, alpha=0.6)
    s = k[steady[k]]
    if len(s):
        ax.errorbar(x[s], y[s], yerr=_log_safe(y[s], ye[s]), xerr=_log_safe(x[s], xe[s]),
                    fmt=marker, color=colour, ms=5, capsize=2, lw=0.8, label=label)
        label = None
    u = k[~steady[k]]
    if len(u):
        ax.plot(x[u], y[u], marker, color=colour, mfc="none", ms=5, label=label)


def guide(ax, slope, x_range, anchor, text, style="--"):
    """A dashed power law x^slope across x_range through the point `anchor`, labelled."""
    x0, y0 = anchor
    x = np.array(x_range, dtype=float)
    y = y0 * (x / x0) ** slope
    ax.plot(x, y, style, color="0.35", lw=1.0)
    ax.annotate(text, (x[-1], y[-1]), textcoords="offset points", xytext=(3, 0), fontsize=8,
                color="0.25", va="center")


def note_unsteady(ax, any_unsteady):
    if any_unsteady:
        ax.text(0.99, 0.01, "open symbols: not steady (not fitted)", transform=ax.transAxes,
                ha="right", va="bottom", fontsize=7, color="0.4")


def finish(fig, axes, path, legend=True):
    for ax in axes:
        ax.grid(True, which="major", alpha=0.25)
        if legend and ax.get_legend_handles_labels()[0]:
            # Outside, on the right: a legend inside would hide points of some sweep.
            ax.legend(frameon=False, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    # bbox "tight" (rcParams) trims the margins in the one draw of savefig; tight_layout
    # would cost a second draw per figure.
    fig.savefig(path)
    plt.close(fig)
