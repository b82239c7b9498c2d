"""Fits behind the sweep figures: power laws, the jamming point phi_c per mu_p, and the regime
boundary J_c where D_cont / D_visc = 1. numpy only (no scipy on the Debian set-up).

Each function returns plain floats (or None when the data cannot decide), so fits.json and the
tests read them directly."""
import math

import numpy as np


def _finite(*columns):
    """The rows where every column is a finite number (and, for logs, positive is checked by the
    caller)."""
    arrays = [np.asarray(c, dtype=float) for c in columns]
    keep = np.ones(len(arrays[0]), dtype=bool)
    for a in arrays:
        keep &= np.isfinite(a)
    return [a[keep] for a in arrays]


def power_law(x, y, y_err=None):
    """y = A x^k by least squares on log y against log x.

    With y_err (standard errors of y), each point is weighted by 1 / sigma_log^2 where
    sigma_log = y_err / y (the error of log y); points with a missing or zero error get the
    median weight. Returns {"exponent", "exponent_err", "prefactor", "n"}, or None with fewer
    than 3 usable points (2 points fit exactly and give no error). exponent_err is the
    standard error of the slope: from the scatter of the residuals (unweighted), or the larger
    of that and the error propagated from y_err (weighted)."""
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    e = np.full(len(x), np.nan) if y_err is None else np.asarray(y_err, dtype=float)
    keep = np.isfinite(x) & np.isfinite(y) & (x > 0) & (y > 0)
    x, y, e = x[keep], y[keep], e[keep]
    n = len(x)
    if n < 3 or np.ptp(np.log(x)) == 0:
        return None
    lx, ly = np.log(x), np.log(y)
    sigma_log = e / y
    weighted = y_err is not None and np.any(np.isfinite(sigma_log) & (sigma_log > 0))
    if weighted:
        good = np.isfinite(sigma_log) & (sigma_log > 0)
        w = np.where(good, 1.0 / np.where(good, sigma_log, 1.0) ** 2, np.nan)
        w = np.where(np.isfinite(w), w, np.nanmedian(w))
    else:
        w = np.ones(n)
    W = w.sum()
    mx, my = (w * lx).sum() / W, (w * ly).sum() / W
    sxx = (w * (lx - mx) ** 2).sum()
    k = (w * (lx - mx) * (ly - my)).sum() / sxx
    a = my - k * mx
    resid = ly - (a + k * lx)
    # Residual scatter (the data's own noise), as in ordinary least squares.
    scatter_var = (w * resid**2).sum() / (n - 2) / sxx
    err = math.sqrt(scatter_var)
    if weighted:
        err = max(err, math.sqrt(1.0 / sxx))  # the error bars' own contribution
    return {"exponent": float(k), "exponent_err": float(err), "prefactor": float(math.exp(a)),
            "n": int(n)}


def critical_law(J, y, y_err=None, sign=-1.0, b_range=(0.05, 1.5)):
    """The study's constitutive law y(J) = y_c + sign * a * J^b (Boyer et al. 2011; PRE 95
    012605 Sec. "Macroscopic rheology"): phi = phi_c - a J^b (sign = -1) or mu = mu_c + a J^b
    (sign = +1). Fits y_c, a and b together.

    Method (variable projection): for a fixed b the model is linear in (y_c, a), so weighted
    linear least squares gives them exactly; the residual chi^2(b) is then minimised over b
    on a log grid in b_range refined by golden-section search. Weights are 1 / y_err^2 when
    errors are given (missing ones get the median), else uniform. Standard errors come from
    the Gauss-Newton covariance (J^T W J)^-1 at the optimum, scaled by the reduced chi^2 when
    it exceeds 1 (scatter larger than the error bars). Needs at least 4 points (3 parameters
    and one degree of freedom). Returns {"y_c", "y_c_err", "a", "a_err", "b", "b_err", "n",
    "reduced_chi2"} or None."""
    J, y = np.asarray(J, dtype=float), np.asarray(y, dtype=float)
    e = np.full(len(J), np.nan) if y_err is None else np.asarray(y_err, dtype=float)
    keep = np.isfinite(J) & np.isfinite(y) & (J > 0)
    J, y, e = J[keep], y[keep], e[keep]
    n = len(J)
    if n < 4 or np.ptp(np.log(J)) == 0:
        return None
    good = np.isfinite(e) & (e > 0)
    if good.any():
        w = np.where(good, 1.0 / np.where(good, e, 1.0) ** 2, np.median(1.0 / e[good] ** 2))
    else:
        w = np.ones(n)

    def linear(b):
        X = np.column_stack([np.ones(n), sign * J**b])
        sw = np.sqrt(w)
        coef, *_ = np.linalg.lstsq(X * sw[:, None], y * sw, rcond=None)
        r = y - X @ coef
        return coef, float((w * r**2).sum())

    grid = np.exp(np.linspace(math.log(b_range[0]), math.log(b_range[1]), 60))
    chi2 = [linear(b)[1] for b in grid]
    i = int(np.argmin(chi2))
    lo, hi = grid[max(i - 1, 0)], grid[min(i + 1, len(grid) - 1)]
    g = (math.sqrt(5) - 1) / 2
    c, d = hi - g * (hi - lo), lo + g * (hi - lo)
    for _ in range(80):
        if linear(c)[1] < linear(d)[1]:
            hi = d
        else:
            lo = c
        c, d = hi - g * (hi - lo), lo + g * (hi - lo)
    b = 0.5 * (lo + hi)
    (y_c, a), chi2_min = linear(b)
    # Jacobian of the model in (y_c, a, b).
    jac = np.column_stack([np.ones(n), sign * J**b, sign * a * J**b * np.log(J)])
    dof = n - 3
    reduced = chi2_min / dof if dof > 0 else float("nan")
    try:
        cov = np.linalg.inv(jac.T @ (w[:, None] * jac))
    except np.linalg.LinAlgError:
        return None
    scale = reduced if (not good.any() or reduced > 1) else 1.0
    errs = np.sqrt(np.abs(np.diag(cov)) * scale)
    return {"y_c": float(y_c), "y_c_err": float(errs[0]), "a": float(a), "a_err": float(errs[1]),
            "b": float(b), "b_err": float(errs[2]), "n": int(n), "reduced_chi2": float(reduced)}


def phi_c_fit(J, phi, phi_err=None):
    """phi(J) = phi_c - a J^b (the study's form): {"phi_c", "phi_c_err", "a", "a_err",
    "gamma_phi", "gamma_phi_err", "n", "reduced_chi2"} or None. See critical_law."""
    f = critical_law(J, phi, phi_err, sign=-1.0)
    if f is None:
        return None
    return {"phi_c": f["y_c"], "phi_c_err": f["y_c_err"], "a": f["a"], "a_err": f["a_err"],
            "gamma_phi": f["b"], "gamma_phi_err": f["b_err"], "n": f["n"],
            "reduced_chi2": f["reduced_chi2"]}


def boundary_crossings(J, ratio):
    """Every J where ratio (D_cont / D_visc) crosses 1 between two consecutive J points,
    interpolated linearly in (log J, log ratio); sorted from large J to small. A point exactly
    at 1 is a crossing at its own J."""
    J, ratio = _finite(J, ratio)
    keep = (J > 0) & (ratio > 0)
    J, ratio = J[keep], ratio[keep]
    order = np.argsort(J)[::-1]
    lj, lr = np.log(J[order]), np.log(ratio[order])
    out = []
    for k in range(len(lj) - 1):
        a, b = lr[k], lr[k + 1]
        if a == 0:
            out.append(float(math.exp(lj[k])))
        elif a * b < 0:
            t = a / (a - b)
            out.append(float(math.exp(lj[k] + t * (lj[k + 1] - lj[k]))))
    if len(lr) and lr[-1] == 0:
        out.append(float(math.exp(lj[-1])))
    return sorted(set(out), reverse=True)


def regime_boundary(J, ratio):
    """J_c at one mu_p: the largest J where D_cont / D_visc crosses 1 (coming down in J from
    the viscous side, the first entry into frictional sliding), interpolated on log axes
    between the bracketing points; None when no two points bracket 1."""
    c = boundary_crossings(J, ratio)
    return c[0] if c else None
