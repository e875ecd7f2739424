"""Deterministic cubature of the defining collision integrals (an independent route).

Written from the seed paper's definitions, not from ``derivations/``: every pair
moment the library uses is the weak-form collision integral (direct rule (3))

    E[h] = int dV1 dV2 M_i(V1) M_j(V2) int dsigma Theta(sigma.g) h(V1, V2, sigma),

with normalized Maxwellians M_k = (b_k/pi)^{3/2} exp(-b_k V^2), b_k = m_k/(2 T_k),
and h a polynomial in V1, V2, sigma, (sigma.g) times Sonine weights of (43).
The prefactors that turn E into each generated function are written next to it
(from the definitions in the functions' docstrings and the paper's (22), (35),
(47)-(49)).

The cubature.  With g = V1 - V2 and y = (b_i V1 + b_j V2)/(b_i + b_j) the Gaussian
factorizes, b_i V1^2 + b_j V2^2 = B y^2 + beta g^2 (B = b_i + b_j,
beta = b_i b_j / B), with unit Jacobian; so

* y: a product Gauss-Hermite rule (the integrand is a polynomial in y: exact);
* |g|: a Gauss rule for the weight rho^2 exp(-rho^2) on [0, inf) (rho = sqrt(beta)|g|),
  built here by Golub-Welsch from its moments at 60 digits (the integrand is a
  polynomial in |g| of either parity: exact);
* sigma: its pole along g-hat, sigma = u g-hat + sqrt(1-u^2)(cos p e1 + sin p e2):
  Theta(sigma.g) is then u >= 0 exactly, Gauss-Legendre in u on [0, 1] and the
  trapezoidal rule in p (exact for the trigonometric polynomials that occur);
* g-hat: every integrand here is made rotation invariant (below), so g-hat is
  fixed along z (factor 4 pi).  The tensor moments (V_x V_y components) are reduced
  to invariants by isotropy: F_i, F_j are isotropic and the collision rule is
  rotation covariant, so e.g. Q_abcd = E[Delta(V1a V1b) V1c V1d] is an isotropic
  tensor A d_ab d_cd + B (d_ac d_bd + d_ad d_bc), and its xy,xy component is
  B = (3 Q_abab - Q_aacc)/30.  ``full_angular`` does the g-hat integral by a
  product rule instead (no isotropy used), to check that reduction.

Every rule is exact for polynomials of the degrees that occur at the default
orders; `moments(..., orders=...)` at two different orders measures that (the
difference is rounding, ~1e-15).
"""

from __future__ import annotations

from functools import lru_cache

import mpmath
import numpy as np

#: (n_y per axis, n_r, n_u, n_p).  The integrands are polynomials of degree <= 8 in y, |g| and u
#: and trigonometric of degree <= 4 in the azimuth, so (4, 5, 5, 6) is already exact (one node
#: fewer in y or |g| is not: test_cubature.py::test_cubature_orders_agree).
SOLVER_ORDERS = (4, 5, 5, 6)
DEFAULT_ORDERS = (5, 6, 7, 10)
HIGHER_ORDERS = (7, 9, 9, 14)


@lru_cache(maxsize=None)
def radial_rule(n):
    """Gauss rule for int_0^inf rho^2 exp(-rho^2) f(rho) drho, n nodes (Golub-Welsch from moments).

    Moments m_k = Gamma((k+3)/2)/2; Cholesky of the Hankel matrix at 60 digits (it is
    ill-conditioned, ~10^(1.5 n), so float would lose the rule beyond n ~ 8).
    """
    with mpmath.workdps(60):
        mom = [mpmath.gamma(mpmath.mpf(k + 3) / 2) / 2 for k in range(2 * n + 1)]
        H = mpmath.matrix(n + 1, n + 1)
        for i in range(n + 1):
            for j in range(n + 1):
                H[i, j] = mom[i + j]
        R = mpmath.cholesky(H).T  # upper triangular, H = R^T R
        a = [R[k, k + 1] / R[k, k] - (R[k - 1, k] / R[k - 1, k - 1] if k > 0 else 0) for k in range(n)]
        b = [R[k + 1, k + 1] / R[k, k] for k in range(n - 1)]
        J = mpmath.matrix(n, n)
        for k in range(n):
            J[k, k] = a[k]
        for k in range(n - 1):
            J[k, k + 1] = J[k + 1, k] = b[k]
        E, Q = mpmath.eigsy(J)
        x = np.array([float(E[k]) for k in range(n)])
        w = np.array([float(mom[0] * Q[0, k] ** 2) for k in range(n)])
    order = np.argsort(x)
    return x[order], w[order]


@lru_cache(maxsize=None)
def _grid(n_y, n_r, n_u, n_p):
    """Unit-width nodes: y (N,3) for weight exp(-y^2), rho (N,), sigma in the frame g-hat = z (N,3), weights (N,)."""
    xh, wh = np.polynomial.hermite.hermgauss(n_y)
    Y = np.stack(np.meshgrid(xh, xh, xh, indexing="ij"), -1).reshape(-1, 3)
    WY = (wh[:, None, None] * wh[None, :, None] * wh[None, None, :]).reshape(-1) / np.pi**1.5
    rho, wr = radial_rule(n_r)
    wr = wr * 4 / np.sqrt(np.pi)  # with the 4 pi of g-hat: pi^{-3/2} 4 pi int rho^2 e^{-rho^2} = 1
    xl, wl = np.polynomial.legendre.leggauss(n_u)
    u, wu = 0.5 * (xl + 1), 0.5 * wl
    p = 2 * np.pi * np.arange(n_p) / n_p
    wp = np.full(n_p, 2 * np.pi / n_p)
    uu, pp = np.meshgrid(u, p, indexing="ij")
    st = np.sqrt(1 - uu**2)
    S = np.stack([st * np.cos(pp), st * np.sin(pp), uu], -1).reshape(-1, 3)
    WS = (wu[:, None] * wp[None, :]).reshape(-1)
    # outer product of the three rules
    y = np.repeat(Y, len(rho) * len(WS), axis=0)
    r = np.tile(np.repeat(rho, len(WS)), len(WY))
    s = np.tile(S, (len(WY) * len(rho), 1))
    w = np.repeat(WY, len(rho) * len(WS)) * np.tile(np.repeat(wr, len(WS)), len(WY)) * np.tile(WS, len(WY) * len(rho))
    return y, r, s, w


def _sonine(b, V):
    """Coefficient of c in the Sonine factor of (43), dimensional (theta V*^2 = b V^2): (b^2V^4 - 5bV^2 + 15/4)/4."""
    v2 = _dot(V, V)
    return 0.25 * (b * b * v2 * v2 - 5 * b * v2 + 3.75)


def _dot(a, b):
    return np.einsum("ij,ij->i", a, b)


def _integrals(b_i, b_j, mu_ji, alpha, y, g, s, w, homogeneous_only=False):
    """The E[...] of every integrand at the given nodes (physical y, g; sigma; weights)."""
    B = b_i + b_j
    V1 = y + (b_j / B) * g
    V2 = y - (b_i / B) * g
    sg = _dot(s, g)  # >= 0 on the hemisphere grid
    V1p = V1 - (mu_ji * (1 + alpha) * sg)[:, None] * s  # direct collision rule (3)
    S1, S2 = _sonine(b_i, V1), _sonine(b_j, V2)
    v1s, v1ps = _dot(V1, V1), _dot(V1p, V1p)
    rate = sg  # Theta(s.g)(s.g)
    d2 = rate * (v1ps - v1s)
    d4 = rate * (v1ps**2 - v1s**2)
    if homogeneous_only:  # what the root search needs (zeta_i and the cumulant equations)
        return {k: np.array([np.dot(w, t) for t in v]) for k, v in
                {"d2": [d2, d2 * S1, d2 * S2], "d4": [d4, d4 * S1, d4 * S2]}.items()}
    # isotropic projections, xy,xy component B = (3 Q_abab - Q_aacc)/30
    t1 = rate * (3 * (_dot(V1p, V1) ** 2 - v1s**2) - (v1ps - v1s) * v1s) / 30  # Delta(V1xV1y) V1xV1y
    v2s = _dot(V2, V2)
    t2 = rate * (3 * (_dot(V1p, V2) ** 2 - _dot(V1, V2) ** 2) - (v1ps - v1s) * v2s) / 30  # Delta(V1xV1y) V2xV2y
    # Delta(V1xV1y) sigma_y V2x: Q_{ab,c,d} = A d_ab d_cd + C (d_ac d_bd + d_ad d_bc); xyyx = C = (3 T2 - T1)/30
    lam = rate * (3 * (_dot(V1p, s) * _dot(V1p, V2) - _dot(V1, s) * _dot(V1, V2)) - (v1ps - v1s) * _dot(s, V2)) / 30
    ww = sg * sg  # Theta(s.g)(s.g)^2 of (22)
    k1 = ww * (3 * _dot(s, V1) ** 2 - v1s) / 30  # sigma_x sigma_y V1x V1y
    k2 = ww * (3 * _dot(s, V2) ** 2 - v2s) / 30
    blk = ww * _dot(s, V1) / 15  # sigma_x sigma_y sigma_y V1x, fully symmetric in sigma: A = Q_aacc/15
    # d/dV_x of Phi_i(1 + c_i S_i) over Phi_i = V_x * [-2 b_i (1 + c_i S_i) + c_i (b_i^2 V^2 - 5 b_i / 2)]
    Dj0 = -2 * b_j
    Dj_c = -2 * b_j * S2 + (b_j * b_j * v2s - 2.5 * b_j)
    Di0 = -2 * b_i
    Di_c = -2 * b_i * S1 + (b_i * b_i * v1s - 2.5 * b_i)
    terms = {
        "d2": [d2, d2 * S1, d2 * S2],
        "d4": [d4, d4 * S1, d4 * S2],
        "tau1": [t1, 0 * t1, t1 * S2],  # h_i (45) in slot 1 carries no Sonine factor: no c_i term
        "tau2": [t2, t2 * S1, 0 * t2],  # h_j in slot 2: no c_j term
        "lam": [lam * Dj0, lam * Dj0 * S1, lam * Dj_c],  # f_i^(0) f_j^(0)': c terms vanish (C6)
        "p": [ww, ww * S1, ww * S2],  # second moments: no c terms
        "ki": [k1],
        "kj": [k2],
        "bulk": [blk * Di0, blk * Di_c, blk * Di0 * S2],
    }
    return {k: np.array([np.dot(w, t) for t in v]) for k, v in terms.items()}


def raw_moments(b_i, b_j, mu_ji, alpha, orders=DEFAULT_ORDERS, homogeneous_only=False):
    """The E[...] integrals (before prefactors), g-hat fixed along z (isotropy reduction)."""
    y, r, s, w = _grid(*orders)
    B = b_i + b_j
    beta = b_i * b_j / B
    g = np.zeros_like(y)
    g[:, 2] = r / np.sqrt(beta)
    return _integrals(b_i, b_j, mu_ji, alpha, y / np.sqrt(B), g, s, w, homogeneous_only)


def full_angular(b_i, b_j, mu_ji, alpha, orders=SOLVER_ORDERS, n_g=4):
    """The same integrals with the g-hat integral done by a product rule (no isotropy reduction).

    g-hat: Gauss-Legendre (n_g) in cos(theta) x trapezoid (2 n_g) in its azimuth; the sigma
    frame is rotated with g-hat (e1, e2 any orthonormal pair perpendicular to it).  The
    tensor moments are then the literal xy components.
    """
    y, r, s, w = _grid(*orders)
    B = b_i + b_j
    beta = b_i * b_j / B
    yy = y / np.sqrt(B)
    xl, wl = np.polynomial.legendre.leggauss(n_g)
    az = 2 * np.pi * np.arange(2 * n_g) / (2 * n_g)
    tot = None
    for ct, wt in zip(xl, wl):
        for ph in az:
            st = np.sqrt(1 - ct * ct)
            e3 = np.array([st * np.cos(ph), st * np.sin(ph), ct])
            e1 = np.cross(e3, [1.0, 0, 0] if abs(e3[0]) < 0.9 else [0, 1.0, 0])
            e1 /= np.linalg.norm(e1)
            e2 = np.cross(e3, e1)
            R = np.stack([e1, e2, e3], 1)  # columns: frame vectors; lab = R @ frame
            g = (r / np.sqrt(beta))[:, None] * e3
            sl = s @ R.T
            part = _literal(b_i, b_j, mu_ji, alpha, yy, g, sl, w * wt * (np.pi / n_g) / (4 * np.pi))
            tot = part if tot is None else {k: tot[k] + part[k] for k in tot}
    return tot


def _literal(b_i, b_j, mu_ji, alpha, y, g, s, w):
    """xy components taken literally (for full_angular)."""
    B = b_i + b_j
    V1 = y + (b_j / B) * g
    V2 = y - (b_i / B) * g
    sg = _dot(s, g)
    V1p = V1 - (mu_ji * (1 + alpha) * sg)[:, None] * s
    S1, S2 = _sonine(b_i, V1), _sonine(b_j, V2)
    dxy = sg * (V1p[:, 0] * V1p[:, 1] - V1[:, 0] * V1[:, 1])
    ww = sg * sg
    t1 = dxy * V1[:, 0] * V1[:, 1]
    t2 = dxy * V2[:, 0] * V2[:, 1]
    lam = dxy * s[:, 1] * (-2 * b_j * V2[:, 0])
    k1 = ww * s[:, 0] * s[:, 1] * V1[:, 0] * V1[:, 1]
    k2 = ww * s[:, 0] * s[:, 1] * V2[:, 0] * V2[:, 1]
    blk = ww * s[:, 0] * s[:, 1] * s[:, 1] * (-2 * b_i * V1[:, 0])
    terms = {"tau1": [t1, t1 * S2], "tau2": [t2, t2 * S1], "lam": [lam], "ki": [k1], "kj": [k2], "bulk": [blk, blk * S2]}
    return {k: np.array([np.dot(w, t) for t in v]) for k, v in terms.items()}


def pair_functions(b_i, b_j, mu_ji, alpha, orders=DEFAULT_ORDERS, homogeneous_only=False):
    """Every generated pair function of granvisc._generated.pairs, by cubature, in its own convention.

    The prefactors (from the definitions):

    * cooling_rate_pair: zeta_i = -(1/(3 n_i T_i)) sum_j int m_i V^2 J_ij, and int psi J_ij =
      n_i n_j sigma^2 chi E[psi(V1') - psi(V1)]: per n_j sigma^2 chi, -(m_i/(3T_i)) E = -(2b_i/3) E.
    * cumulant_equation_pair: the linearized fourth moment of (35) (equations.md),
      -30 n_i (T_i/m_i)^2 [zeta_i^(0)(1 + c_i/2) + sum_k zeta_i^(k) c_k] = Omega_i, per n_i n_j sigma^2 chi and
      times (2b_i)^2/30: e = z + (2b_i)^2/30 W with W = E[Delta V^4 ...] and z0/2 added to the c_i term.
    * tau_first_slot_pair: -(1/(n_i T_i^2)) int m_i V_xV_y J_ij[h_i, f_j], h_i = f_iM m_i V_xV_y (45):
      -(m_i/T_i)^2 E = -4 b_i^2 E.
    * tau_second_slot_pair: h_j in slot 2: -(m_i m_j/T_i^2) E = -4 b_i^2 (mu_ji/mu_ij) E.
    * lambda_pair: T_i Lambda~_ij (49), from (21) expanded to first order in a:
      f_j(V2 - a sigma sigma_y x) -> -a sigma sigma_y df_j/dV2x; T_i (1/(n_iT_i^2)) m_i (-1) E = -2 b_i E
      with the gradient weight -2 b_j V2x (+ cumulant part, which must integrate to 0).
    * pressure_pair: (22) trace / 3, per m_i mu_ji (1+alpha) chi sigma^3 n_i n_j: (1/2)(1/3) E[(s.g)^2].
    * collisional_viscosity_pair: eta^c = -P^c_xy / a of (22) to first order in a: k_i = (1/2) m_i mu_ji
      m_i/T_i^2 E = 2 b_i^2 mu_ji E, k_j = 2 b_j^2 mu_ij E, bulk = -(1/2) E[(s.g)^2 s_x s_y s_y dPhi_i/dV1x / Phi_i].
    """
    E = raw_moments(b_i, b_j, mu_ji, alpha, orders, homogeneous_only)
    mu_ij = 1 - mu_ji
    z = -2 * b_i / 3 * E["d2"]
    kk = (2 * b_i) ** 2 / 30
    W = E["d4"]
    e = (z[0] + kk * W[0], z[0] / 2 + z[1] + kk * W[1], z[2] + kk * W[2])
    if homogeneous_only:
        return {"cooling_rate_pair": tuple(z), "cumulant_equation_pair": e}
    t1 = -4 * b_i**2 * E["tau1"]
    t2 = -4 * b_i**2 * mu_ji / mu_ij * E["tau2"]
    lam = -2 * b_i * E["lam"]
    pp = E["p"] / 6
    kv = (2 * b_i**2 * mu_ji * E["ki"][0], 2 * b_j**2 * mu_ij * E["kj"][0]) + tuple(-0.5 * E["bulk"])
    return {
        "cooling_rate_pair": tuple(z),
        "cumulant_equation_pair": e,
        "tau_first_slot_pair": tuple(t1),
        "tau_second_slot_pair": tuple(t2),
        "lambda_pair": tuple(lam),  # (value, c_i coefficient, c_j coefficient): the last two are 0
        "pressure_pair": tuple(pp),  # likewise
        "collisional_viscosity_pair": kv,
    }


# ------------------------------------------------------------------ independent solver
from _reference import chi_51  # noqa: E402  (the paper's (51), transcribed independently)


def solve_binary(m, d, x, phi, alpha, thermostat="driven", cumulants=True, orders=SOLVER_ORDERS):
    """Homogeneous state and eta* of a binary mixture from the cubature pair moments (T = 1).

    alpha: the 2x2 symmetric matrix alpha_ij.  chi_ij from chi_51.  The root ln(T1/T2) of
    zeta_1 = zeta_2 by scipy's brentq; c_i from the linear cumulant equations at each trial
    temperature ratio; then (46), (50), (36) assembled here (units: frequencies per n, as the
    reduced units (60)-(61) need only ratios).  The default orders are exact for these integrands
    (test_cubature.py::test_cubature_orders_agree).
    """
    from scipy.optimize import brentq, root_scalar

    m = np.asarray(m, float)
    d = np.asarray(d, float)
    x = np.asarray(x, float)
    alpha = np.asarray(alpha, float)
    chi = chi_51(phi, x, d)
    sig = 0.5 * (d[:, None] + d[None, :])
    n = phi / (np.pi / 6 * np.sum(x * d**3))
    nu = x[None, :] * sig**2 * chi  # n_j sigma_ij^2 chi_ij per n
    def pairs(l, full):
        e = np.exp([l, 0.0])
        g = e / np.sum(x * e)
        b = m / (2 * g)
        return g, b, {(i, j): pair_functions(b[i], b[j], m[j] / (m[i] + m[j]), alpha[i, j], orders, not full)
                      for i in range(2) for j in range(2)}

    def state(l, full=False):
        g, b, P = pairs(l, full)
        A = np.zeros((2, 2))
        rhs = np.zeros(2)
        for i in range(2):
            for j in range(2):
                e0, ei, ej = P[i, j]["cumulant_equation_pair"]
                A[i, i] += nu[i, j] * ei
                A[i, j] += nu[i, j] * ej
                rhs[i] -= nu[i, j] * e0
        c = np.linalg.solve(A, rhs) if cumulants else np.zeros(2)
        zeta = np.zeros(2)
        for i in range(2):
            for j in range(2):
                z0, zi, zj = P[i, j]["cooling_rate_pair"]
                zeta[i] += nu[i, j] * (z0 + zi * c[i] + zj * c[j])
        return g, b, c, zeta, P

    def F(l):
        zeta = state(l)[3]
        return zeta[0] - zeta[1]

    if np.all(alpha == 1):
        l = 0.0
    else:  # secant from the equal-temperature start, then a bracketed polish (bounded loops)
        sol = root_scalar(F, x0=0.0, x1=0.05, method="secant", xtol=1e-14, rtol=1e-14, maxiter=50)
        l = sol.root
        if not sol.converged or abs(F(l)) > 1e-12 * np.sum(nu):
            l = brentq(F, -2.0, 2.0, xtol=1e-14, rtol=1e-14, maxiter=200)
    g, b, c, zeta, P = state(l, full=True)
    zmix = float(np.sum(x * g * zeta))
    kappa = 1.0 if thermostat == "driven" else 0.0
    tau = np.zeros((2, 2))
    rhs = 1 / g
    kco = np.zeros(2)
    bulk = 0.0
    p_c = 0.0
    for i in range(2):
        for j in range(2):
            mu_ji = m[j] / (m[i] + m[j])
            a = alpha[i, j]
            t0, _, tj = P[i, j]["tau_first_slot_pair"]  # (46)-(47): h_i with f_j
            tau[i, i] += nu[i, j] * (t0 + tj * c[j])
            t0, ti, _ = P[i, j]["tau_second_slot_pair"]  # (48): f_i with h_j
            tau[i, j] += nu[i, j] * (t0 + ti * c[i])
            rhs[i] = rhs[i] - n * x[j] * sig[i, j] ** 3 * chi[i, j] * P[i, j]["lambda_pair"][0] / g[i]
            ki, kj, k0, kci, kcj = P[i, j]["collisional_viscosity_pair"]
            pre = chi[i, j] * sig[i, j] ** 3 * (1 + a)
            kco[i] += pre * x[j] * ki
            kco[j] += pre * x[i] * kj
            bulk += pre * m[i] * mu_ji * sig[i, j] * x[i] * x[j] * (k0 + kci * c[i] + kcj * c[j])
            p_c += n * pre * m[i] * mu_ji * x[i] * x[j] * P[i, j]["pressure_pair"][0]
    tau[np.diag_indices(2)] -= (1 + kappa) * zmix / 2
    X = np.linalg.solve(tau, rhs)
    nu_ref = np.sqrt(np.pi) * sig[0, 1] ** 2 * np.sqrt(2 * (1 / m[0] + 1 / m[1]))
    eta_i = x * g**2 * X * nu_ref
    eta_k = float(np.sum(eta_i))
    eta_c = float(n * np.sum(kco * eta_i) + n * n * bulk * nu_ref)
    return {"eta": eta_k + eta_c, "eta_kinetic": eta_k, "eta_collisional": eta_c, "zeta": zmix / nu_ref,
            "pressure": 1 + p_c, "gamma": g, "c": c, "temperature_ratio": float(np.exp(l))}
