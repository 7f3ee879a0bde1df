# SPDX-License-Identifier: BSD-3-Clause
"""phi_J from a volume-fraction scan: the weighted fit of eta_r = (1 - phi/phi_J)^-2.

The law is linear in 1/phi_J after eta_r^(-1/2) = 1 - phi/phi_J, so the fit is a one-parameter
weighted least squares on y = eta_r^(-1/2), with sigma_y = sigma_eta / (2 eta_r^(3/2)). It returns
phi_J, its standard error (scaled by sqrt(chi2/dof) when the scatter exceeds the error bars) and
chi2/dof, the fit quality. Beside it, with three points or more, the same form with a free
amplitude A (fit_phij_amplitude).

fit_groups: groups are the points with equal values of every varied key except system.phi (or --by). Points
that shear-jammed, failed, or have eta_r_err = 0 are left out, and so are those whose summary.json
does not say "steady": true, unless --include-unsteady.
"""
import math

import numpy as np

from . import sweeps


def fit_phij(phi, eta, err):
    """(phi_J, phi_J_err, chi2_per_dof, points) of eta = (1 - phi/phi_J)^-2."""
    phi, eta, err = (np.asarray(a, dtype=float) for a in (phi, eta, err))
    keep = (eta > 1) & (err > 0) & np.isfinite(eta) & np.isfinite(err)
    phi, eta, err = phi[keep], eta[keep], err[keep]
    n = len(phi)
    if n < 2:
        return math.nan, math.nan, math.nan, n
    y = eta ** -0.5                      # = 1 - b phi, b = 1/phi_J
    sy = 0.5 * err * eta ** -1.5
    w = 1 / sy ** 2
    b = np.sum(w * phi * (1 - y)) / np.sum(w * phi ** 2)
    sb = 1 / math.sqrt(np.sum(w * phi ** 2))
    chi2 = float(np.sum(w * (1 - y - b * phi) ** 2) / (n - 1))
    if chi2 > 1:
        sb *= math.sqrt(chi2)
    return 1 / b, sb / b ** 2, chi2, n


def fit_phij_amplitude(phi, eta, err):
    """(phi_J, phi_J_err, A, chi2_per_dof, points) of eta = A (1 - phi/phi_J)^-2: the paper's
    form with a free amplitude, for data whose shape the paper's A = 1 does not fit. Linear
    again: eta^(-1/2) = c0 + c1 phi with c0 = A^(-1/2), c1 = -c0/phi_J."""
    phi, eta, err = (np.asarray(a, dtype=float) for a in (phi, eta, err))
    keep = (eta > 0) & (err > 0) & np.isfinite(eta) & np.isfinite(err)
    phi, eta, err = phi[keep], eta[keep], err[keep]
    n = len(phi)
    if n < 3:
        return math.nan, math.nan, math.nan, math.nan, n
    y = eta ** -0.5
    w = (0.5 * err * eta ** -1.5) ** -2
    X = np.stack([np.ones(n), phi], axis=1)
    cov = np.linalg.inv(X.T @ (w[:, None] * X))
    c = cov @ (X.T @ (w * y))
    chi2 = float(np.sum(w * (y - X @ c) ** 2) / (n - 2))
    if chi2 > 1:
        cov = cov * chi2
    pj = -c[0] / c[1]
    grad = np.array([-1 / c[1], c[0] / c[1] ** 2])
    return pj, math.sqrt(grad @ cov @ grad), c[0] ** -2, chi2, n


def fitted(rows, include_unsteady=False):
    """The rows a fit uses: finished, and steady unless include_unsteady."""
    return [r for r in rows if r["status"] == "finished"
            and (include_unsteady or sweeps.steady(r))]


def fit_groups(table, by=None, include_unsteady=False):
    """Rows of (group values..., phi_J, phi_J_err, chi2_dof, points, left_out) of a sweep table;
    left_out counts the finished points that were not steady (and not fitted)."""
    keys = by if by is not None else [k for k in table["keys"] if k != "system.phi"]
    groups = sweeps.group(table, keys)
    out = []
    for values, rows in groups:
        ok = fitted(rows, include_unsteady)
        phi = [float(r["system.phi"]) for r in ok]
        eta, err = [float(r["eta_r"]) for r in ok], [float(r["eta_r_err"]) for r in ok]
        fit, free = fit_phij(phi, eta, err), fit_phij_amplitude(phi, eta, err)
        left_out = sum(r["status"] == "finished" for r in rows) - len(ok)
        out.append(dict(zip(keys, values), phi_J=fit[0], phi_J_err=fit[1], chi2_dof=fit[2],
                        points=fit[3], left_out=left_out, phi_J_free=free[0],
                        phi_J_free_err=free[1], amplitude=free[2], chi2_dof_free=free[3]))
    return keys, out
