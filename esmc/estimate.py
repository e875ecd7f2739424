"""Estimates from the time series: eta* in the a* -> 0 limit (64), and standard errors over replicas.

Every replica is an independent realisation (own initial state, own random
stream), so the standard error of any time-averaged quantity is the spread of
its per-replica values over :math:`\\sqrt R`; no assumption about time
correlations is needed.

Two estimators of :math:`\\eta^* = -\\lim P^*_{xy}/a^*` (eq. (64)):

``"plateau"`` (one shear rate; the default before the two-rate line)
    The time average over the window :math:`s > s_{\\rm burn}` (:math:`s = \\int\\nu dt`)
    of :math:`-P^*_{xy}(t)/a^*(t)`, per replica, then the mean over replicas.
    :math:`P^k_{xy}` relaxes from the Maxwellian start as :math:`e^{-t/\\tau}`,
    :math:`\\nu\\tau \\approx \\eta^{k*}` (below 1 in all cases here; :math:`P^c_{xy}` follows at once), so after
    the default burn-in of 5 the transient left in a 55-long window averages
    to below 1e-4 of :math:`\\eta^*`.  Its bias is the
    non-Newtonian (Burnett and beyond) correction, even in the shear rate:
    :math:`\\eta^*(a^*) = \\eta^*(0) + k a^{*2} + O(a^{*4})`.  At Fig. 5's point long runs give
    :math:`\\eta^*(0) = 1.5170 \\pm 0.0024` (the theory: 1.5168) and :math:`k = -0.49 \\pm 0.19`,
    i.e. :math:`-0.32\\,a^{*2}` relative; for one dilute elastic species
    :math:`\\eta^*(0) = 0.6368 \\pm 0.0018` (exact: 0.635) and :math:`k/\\eta^*(0) = -0.54 \\pm 0.12`
    (``benchmarks/bench_esmc_estimator.py reference [--system dilute]``).  So the
    default :math:`a^*(0) = 0.1`, which heats to a mean :math:`a^* \\approx 0.07` over 60
    collision times, is biased by -0.17 % (Fig. 5) to -0.3 % (dilute): below the
    noise of runs of seconds, while the noise (which scales as :math:`1/a^*`) is
    3x lower than at :math:`a^* = 0.025`.  (The note below corrects these biases.)

``"extrapolate"``
    Replicas at several shear rates; the per-rate plateau values are fitted
    by weighted least squares to :math:`\\eta_0 + k\\,a^{*2}` and :math:`\\eta_0` is
    reported (with the standard error from the fit).  Removes the
    :math:`O(a^{*2})` bias at the price of more noise.

``"auto"`` (the default, ``esmc.defaults``)
    ``"extrapolate"`` when the run has two or more shear rates (the default
    ``shear = (0.1, 0.2)``), else ``"plateau"``.

Note (2026-12, ``benchmarks/bench_esmc_coverage.py``): the plateau biases quoted above
were underestimated.  Measured against the exact dilute elastic value
(:math:`\\eta^* = 5/8 \\times 1.016034`), the plateau at :math:`a^*(0) = 0.1` is low by
0.7-1 % (:math:`k/\\eta^*(0) \\approx -0.8`), several times its own error bar at
:math:`10^5` particles; the default is therefore the two-rate extrapolation.

Error bars.  ``eta_stderr`` is the standard error of the reported :math:`\\eta^*` over
replicas: for the plateau the spread of the per-replica values over :math:`\\sqrt R`; for
the extrapolation the propagated error of the intercept,
:math:`\\sqrt{\\sum_g c_g^2\\,\\mathrm{se}_g^2}` with :math:`\\eta_0 = \\sum_g c_g\\bar\\eta_g` over the
shear groups.  Both are estimates from few replicas, so ``eta_ci95`` uses Student's t:
:math:`R - 1` degrees of freedom for the plateau, the Welch-Satterthwaite number for the
extrapolation (:func:`eta_estimate`).  The interval covers the noise and the
:math:`O(a^{*2})` bias the extrapolation removes; it does not cover the :math:`O(a^{*4})`
remainder, the time step and the finite particle number (checked below the error bar
by the coverage benchmark).
"""

from __future__ import annotations

import numpy as np

from .layout import (
    S_ASTAR,
    S_CLIP,
    S_NBOUND,
    S_LNT,
    S_NCAND,
    S_NCOLL,
    S_NSTEPS,
    S_NU,
    S_PC,
    S_PC70,
    S_PK,
    S_SPECIES,
    S_ZETA,
    S_ZETA_ACC,
)

ESTIMATORS = ("auto", "plateau", "extrapolate")


def resolve_estimator(estimator: str, n_rates: int, replicas: int = 2**62) -> str:
    """``"auto"`` (the default) is ``"extrapolate"`` when the run has two or more shear rates with at least
    2 replicas each, else ``"plateau"`` (a tiny run of 2-3 replicas: the mean over its rates, not bias-corrected)."""
    if estimator == "auto":
        return "extrapolate" if n_rates >= 2 and replicas // max(n_rates, 1) >= 2 else "plateau"
    return estimator


def bin_means(series: np.ndarray):
    """Per-bin means of the accumulated series.

    Parameters
    ----------
    series : ndarray (R, nbins, nq)
        Accumulated sums (``S_*`` layout of :mod:`esmc.layout`).

    Returns
    -------
    s_end : ndarray (nbins,)
        :math:`\\nu`-time at the end of each bin (replica 0; equal for all replicas).
    means : ndarray (R, nbins, nq)
        Per-step means in each bin (NaN for empty bins).
    filled : ndarray (nbins,) bool
        Bins that every replica has completed.
    """
    n = series[:, :, S_NSTEPS]
    full = n.max() if n.size else 0.0
    filled = np.all(n == full, axis=0) & (full > 0)
    with np.errstate(invalid="ignore", divide="ignore"):
        means = series / n[:, :, None]
    means[:, :, S_NU] = series[:, :, S_NU]
    return series[0, :, S_NU], means, filled


def timeseries(series: np.ndarray, s: int, dim: int = 3) -> dict:
    """The per-bin time series (reduced units) from the accumulated series of ``s`` species in dimension ``dim``.

    Returns a dict of arrays: ``s`` (nbins) the :math:`\\nu`-time at the end of each
    bin; and per replica (R, nbins): ``a_star``, ``pxy_kinetic``,
    ``pxy_collisional``, ``pxy_collisional_accepted`` (literal (70)),
    ``pressure`` (:math:`p^* = \\mathrm{tr}P^*/d`: the mean of the d diagonal elements), ``pressure_kinetic``,
    ``pressure_collisional``, ``zeta``, ``zeta_accepted``, ``ln_T`` (relative to
    the nominal :math:`T(0)`), ``candidates``, ``collisions``, ``bound_raises``,
    ``clipped`` (per step means); (R, nbins, s) ``gamma``, ``q`` and ``c`` (from the bin
    means, :math:`c_i = 2(\\bar q_i/\\bar\\gamma_i^2 - 1)`); and ``eta`` = :math:`-P^*_{xy}/a^*`
    (NaN where :math:`a^* = 0`).
    """
    s_end, m, filled = bin_means(series)
    keep = filled
    m = m[:, keep]
    pk = m[:, :, S_PK : S_PK + 6]
    pc = m[:, :, S_PC : S_PC + 6]
    pc70 = m[:, :, S_PC70 : S_PC70 + 6]
    a = m[:, :, S_ASTAR]
    out = {
        "s": s_end[keep],
        "a_star": a,
        "pxy_kinetic": pk[:, :, 3],
        "pxy_collisional": pc[:, :, 3],
        "pxy_collisional_accepted": pc70[:, :, 3],
        "pressure_kinetic": pk[:, :, :dim].mean(axis=-1),
        "pressure_collisional": pc[:, :, :dim].mean(axis=-1),
        "pressure_collisional_accepted": pc70[:, :, :dim].mean(axis=-1),
        "pressure_tensor_kinetic": pk,
        "pressure_tensor_collisional": pc,
        "zeta": m[:, :, S_ZETA],
        "zeta_accepted": m[:, :, S_ZETA_ACC],
        "ln_T": m[:, :, S_LNT],
        "candidates": m[:, :, S_NCAND],
        "collisions": m[:, :, S_NCOLL],
        "bound_raises": m[:, :, S_NBOUND],
        "clipped": m[:, :, S_CLIP],
        "gamma": m[:, :, S_SPECIES : S_SPECIES + s],
        "q": m[:, :, S_SPECIES + s : S_SPECIES + 2 * s],
    }
    out["c"] = cumulant(out["q"], out["gamma"])
    out["pressure"] = out["pressure_kinetic"] + out["pressure_collisional"]
    with np.errstate(invalid="ignore", divide="ignore"):
        out["eta"] = np.where(a > 0, -(out["pxy_kinetic"] + out["pxy_collisional"]) / np.where(a > 0, a, 1.0), np.nan)
        out["eta_kinetic"] = np.where(a > 0, -out["pxy_kinetic"] / np.where(a > 0, a, 1.0), np.nan)
        out["eta_collisional"] = np.where(a > 0, -out["pxy_collisional"] / np.where(a > 0, a, 1.0), np.nan)
    return out


def window_mask(s_end: np.ndarray, bin_width: float, burn_in: float) -> np.ndarray:
    """Bins that lie entirely after the burn-in (start of bin >= ``burn_in``)."""
    return (s_end - bin_width) >= burn_in - 1e-9 * max(1.0, burn_in)


def mean_stderr(values: np.ndarray):
    """Mean over replicas (axis 0) and its standard error (NaN with fewer than 2 replicas)."""
    v = np.asarray(values, dtype=float)
    mean = v.mean(axis=0)
    if v.shape[0] < 2:
        return mean, np.full_like(mean, np.nan)
    return mean, v.std(axis=0, ddof=1) / np.sqrt(v.shape[0])


def cumulant(q, gamma):
    """Fourth cumulant (43) :math:`c_i = 2(\\langle q_i\\rangle/\\langle\\gamma_i\\rangle^2 - 1)` from averages.

    :math:`q_i = m_i^2\\langle V^4\\rangle_i/(15T^2)` and :math:`\\gamma_i = T_i/T` are averaged first
    (over a bin, or a window), then combined: the average of the per-step ratios
    :math:`2(\\langle V^4\\rangle_i/[15(T_i/m_i)^2] - 1)` of :math:`N_i` particles would be biased
    by :math:`-4/(3N_i+2)` (for a Maxwellian: -0.0013 at :math:`N_i = 1000`, -0.12 at 10).
    """
    with np.errstate(invalid="ignore", divide="ignore"):
        return 2.0 * (np.asarray(q) / np.asarray(gamma) ** 2 - 1.0)


#: Window averages per replica (the means of the per-bin series).
AVERAGED = (
    "a_star", "eta", "eta_kinetic", "eta_collisional", "pressure", "pressure_kinetic",
    "pressure_collisional", "pressure_collisional_accepted", "pxy_kinetic", "pxy_collisional",
    "pxy_collisional_accepted", "zeta", "zeta_accepted", "gamma", "q", "candidates", "collisions",
    "bound_raises", "clipped",
)


def replica_averages(ts: dict, mask: np.ndarray) -> dict:
    """Per-replica time averages over the window ``mask`` of the series in ``ts``.

    ``c`` is :func:`cumulant` of the window averages of ``q`` and ``gamma``;
    ``a_star2`` the window average of :math:`a^{*2}`.
    """
    out = {}
    for k in AVERAGED:
        # contiguous rows: each replica's mean is summed in the same order whatever the
        # number of replicas in the array (esmc.api.combine of replica blocks is bit-exact)
        x = np.ascontiguousarray(ts[k][:, mask])
        out[k] = x.mean(axis=1)
    out["c"] = cumulant(out["q"], out["gamma"])
    out["a_star2"] = np.ascontiguousarray(ts["a_star"][:, mask] ** 2).mean(axis=1)
    return out


def _welch_dof(terms, counts):
    """Welch-Satterthwaite degrees of freedom of a sum of independent variance terms ``c_g^2 se_g^2``."""
    terms = np.asarray(terms, float)
    den = float(np.sum(terms**2 / np.maximum(np.asarray(counts, float) - 1.0, 1.0)))
    return float(np.sum(terms) ** 2 / den) if den > 0 else float("nan")


def eta_estimate(values: np.ndarray, a2: np.ndarray, groups: np.ndarray, estimator: str,
                 confidence: float = 0.95) -> dict:
    """eta* from per-replica window averages, its standard error, degrees of freedom and confidence interval.

    Parameters
    ----------
    values, a2, groups : ndarray (R,)
        Per-replica window averages of :math:`-P^*_{xy}/a^*` and :math:`a^{*2}`, and the imposed
        shear rate of each replica.
    estimator : {"plateau", "extrapolate"}
        (``"auto"`` resolved by :func:`resolve_estimator`).

    Returns
    -------
    dict
        ``eta``, ``stderr``, ``dof``, ``ci`` ([lo, hi], Student t at ``confidence``; NaN for one
        replica), ``slope`` and ``slope_stderr`` (:math:`k`; NaN for the plateau), ``bias``
        (what the extrapolation removed: the plateau mean of all replicas minus :math:`\\eta_0`;
        0 for the plateau), ``plateau`` (the plateau mean of all replicas).
    """
    from scipy import stats

    values = np.asarray(values, float)
    plateau = float(values.mean())
    if estimator == "extrapolate":
        labels = np.unique(groups)
        eta0, se, k, sek = fit_a2(a2, values, groups)
        # eta0 = sum_g c_g mean_g: the weighted LS intercept is linear in the group means
        xs, ws, ses, ns = [], [], [], []
        for g in labels:
            sel = groups == g
            m, sg = mean_stderr(values[sel])
            xs.append(a2[sel].mean())
            ses.append(float(sg))
            ws.append(1.0 / max(float(sg), 1e-150) ** 2)
            ns.append(int(sel.sum()))
        x, w = np.array(xs), np.array(ws)
        A = np.stack([np.ones_like(x), x], axis=1)
        cov = np.linalg.inv(A.T @ (w[:, None] * A))
        c = (cov @ (A.T * w))[0]
        dof = _welch_dof((c * np.array(ses)) ** 2, ns)
        bias = plateau - eta0
    else:
        m, se = mean_stderr(values)
        eta0, se = float(m), float(se)
        k = sek = float("nan")
        dof = float(values.size - 1)
        bias = 0.0
    if values.size >= 2 and np.isfinite(se) and np.isfinite(dof) and dof > 0:
        q = float(stats.t.ppf(0.5 + 0.5 * confidence, dof))
        ci = [eta0 - q * se, eta0 + q * se]
    else:
        ci = [float("nan"), float("nan")]
    return dict(eta=float(eta0), stderr=float(se), dof=float(dof) if values.size >= 2 else float("nan"), ci=ci,
                slope=float(k), slope_stderr=float(sek), bias=float(bias), plateau=plateau)


def fit_a2(a2: np.ndarray, eta: np.ndarray, groups: np.ndarray):
    """Weighted least-squares fit of per-replica ``eta`` to :math:`\\eta_0 + k a^{*2}` over shear groups.

    Each group (replicas at one imposed shear rate) contributes its mean
    :math:`(\\overline{a^{*2}}, \\bar\\eta)` with weight :math:`1/\\mathrm{se}^2`.

    Returns
    -------
    eta0, eta0_stderr, k, k_stderr : float
    """
    labels = np.unique(groups)
    if labels.size < 2:
        raise ValueError("the extrapolate estimator needs replicas at two or more shear rates")
    eta = np.asarray(eta, float)
    if np.all(eta == eta.ravel()[0]):  # e.g. eta_c* = 0 exactly in the Boltzmann limit (phi = 0)
        return float(eta.ravel()[0]), 0.0, 0.0, 0.0
    xs, ys, ws = [], [], []
    for g in labels:
        sel = groups == g
        if sel.sum() < 2:
            raise ValueError("the extrapolate estimator needs at least 2 replicas per shear rate")
        m, se = mean_stderr(eta[sel])
        xs.append(a2[sel].mean())
        ys.append(m)
        ws.append(1.0 / max(float(se), 1e-150) ** 2)
    x = np.array(xs)
    y = np.array(ys)
    w = np.array(ws)
    A = np.stack([np.ones_like(x), x], axis=1)
    cov = np.linalg.inv(A.T @ (w[:, None] * A))
    coef = cov @ (A.T @ (w * y))
    return float(coef[0]), float(np.sqrt(cov[0, 0])), float(coef[1]), float(np.sqrt(cov[1, 1]))
