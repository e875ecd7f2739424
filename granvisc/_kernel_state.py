"""The homogeneous state (35) inside the per-point kernel: cooling rates, cumulants, the temperature-ratio roots.

Part of the kernel (:mod:`granvisc._kernel` solves one point with these): plain
Python in the subset that Numba compiles in nopython mode.  Imported normally it
*is* the plain-Python engine; :mod:`granvisc._engine` compiles the same source with
Numba for the ``numba`` engine (every function here, and the generated pair
functions it calls, become ``numba.njit`` functions).

Units: T = 1 and collision frequencies per total number density n (see
:mod:`granvisc._kernel`).  The work arrays W1 (NW1, s) and W2 (NW2, s, s) are
allocated by the caller; their rows are named below.
"""

from math import exp, expm1, isfinite, sqrt

import numpy as np

from ._generated.fast import cooling_maxwell_pair, cooling_maxwell_self, homogeneous_pair, homogeneous_self
from .status import NO_CONVERGENCE, NO_ROOT, OK

#: Numba options beyond the library's defaults (granvisc._engine), by function (the generated pair
#: functions by the name imported here).  ``inline="always"``: the binary root search evaluates
#: :func:`state2` about 9 times per point, and as separate functions it and the generated pair
#: terms cost a call each (arguments and tuple results through memory): inlined into the secant,
#: bracketing and Brent loops the compiled N = 1 kernel takes about 0.75-0.8 of the CPU time per point.
#: The arithmetic is the same (Numba inlines its own IR; no fast-math), so the results are bit for bit
#: those of the calls.
NUMBA_FUNCTION_OPTIONS = {name: {"inline": "always"} for name in (
    "state2", "residual2", "homogeneous_pair", "homogeneous_self", "cooling_maxwell_pair", "cooling_maxwell_self")}

def solve_linear(A, b, x, s):
    """Solve A x = b (s x s) by Gaussian elimination with partial pivoting; A, b are overwritten.

    The system is equilibrated first (each row, then each column, scaled to a largest
    entry of 1; x is unscaled at the end), so that the singularity test - a pivot below
    1e-14 of the equilibrated matrix - depends neither on the units of the equations
    and unknowns nor on their order: the kinetic system (46) of a mass ratio 1e5 has
    rows and columns 1e9 apart, and an unscaled test against the largest entry declared
    it singular in one species order and not in the other.

    Returns False when the matrix is singular to working precision.
    """
    cs = np.empty(s)
    for i in range(s):
        r = 0.0
        for j in range(s):
            r = max(r, abs(A[i, j]))
        if r == 0.0 or not isfinite(r):
            return False
        for j in range(s):
            A[i, j] /= r
        b[i] /= r
    for j in range(s):
        c = 0.0
        for i in range(s):
            c = max(c, abs(A[i, j]))
        if c == 0.0:
            return False
        cs[j] = c
        for i in range(s):
            A[i, j] /= c
    for k in range(s):
        p = k
        for i in range(k + 1, s):
            if abs(A[i, k]) > abs(A[p, k]):
                p = i
        if not (abs(A[p, k]) > 1e-14):
            return False
        if p != k:
            for j in range(s):
                t = A[k, j]
                A[k, j] = A[p, j]
                A[p, j] = t
            t = b[k]
            b[k] = b[p]
            b[p] = t
        for i in range(k + 1, s):
            f = A[i, k] / A[k, k]
            for j in range(k, s):
                A[i, j] -= f * A[k, j]
            b[i] -= f * b[k]
    for i in range(s - 1, -1, -1):
        acc = b[i]
        for j in range(i + 1, s):
            acc -= A[i, j] * x[j]
        x[i] = acc / A[i, i]
    for i in range(s):
        x[i] /= cs[i]
    return True


# Work arrays.  W1 has shape (NW1, s), W2 (NW2, s, s); each row has one name and one use.
#: rows of W1: gamma_i, c_i, zeta_i, a right-hand side, b_i = m_i/(2 T_i), ln T_i, the Newton residual, a
#: trial residual, a trial point, the Newton step, the kinetic unknowns X_i of (46), the c = 0 part of
#: zeta_i, the frequency scale (column 0), sqrt(b_i), the Maxwellian root's ln T_i, the coefficient of
#: eta^k_i in eta^c (50)
G_, C_, ZETA_, RHS_, B_, LOGT_, F_, FP_, TRIAL_, DL_, X_, Z0_, SCALE_, RB_, LM_, KCOEF_ = range(16)
NW1 = 16
#: rows of W2: nu_ij = x_j sigma_ij^2 chi_ij, the cumulant matrix, the Newton Jacobian, tau_ij of (46),
#: the c-coefficients of zeta_i, mu_ij = m_i/(m_i + m_j), sqrt(b_i + b_j), sigma_ij, D_ij
NU_, A_, J_, TAU_, ZC_, MU_, RBIJ_, SIG_, D_ = range(9)
NW2 = 9


def homogeneous_eval(logt, m, x, alpha, s, cumulants, W1, W2):
    """Fill gamma, c, zeta (rows of W1) for log-temperatures ``logt``.

    gamma_i ∝ exp(logt_i) with sum x_i gamma_i = 1; b_i = m_i/(2 gamma_i) (T = 1);
    ``W2[NU_]`` holds x_j sigma_ij^2 chi_ij (the collision frequencies per n).
    zeta_i = sum_j nu_ij [z0 + z_i c_i + z_j c_j] ((35), cooling_rate_pair); with
    cumulants the c_k solve the linear fourth-moment equations of (35)
    (cumulant_equation_pair).  Self collisions use the ``*_self`` forms.  Returns
    False if the cumulant system is singular.
    """
    gamma = W1[G_]
    c = W1[C_]
    zeta = W1[ZETA_]
    b = W1[B_]
    rb = W1[RB_]
    nu = W2[NU_]
    mu = W2[MU_]
    rbij = W2[RBIJ_]
    tot = 0.0
    for k in range(s):
        gamma[k] = exp(logt[k])
        tot += x[k] * gamma[k]
    for k in range(s):
        gamma[k] = gamma[k] / tot
        b[k] = 0.5 * m[k] / gamma[k]
        rb[k] = sqrt(b[k])
        zeta[k] = 0.0
        c[k] = 0.0
    Dm = W2[D_]
    for i in range(s):
        Dm[i, i] = 0.0
        for j in range(i + 1, s):
            rbij[i, j] = sqrt(b[i] + b[j])
            rbij[j, i] = rbij[i, j]
            # D_ij = mu_ij b_j - mu_ji b_i = m_i m_j (T_i - T_j) / (2 (m_i + m_j) T_i T_j), with
            # T_i - T_j = exp(l_j) expm1(l_i - l_j) / tot free of cancellation
            dg = exp(logt[j]) * expm1(logt[i] - logt[j]) / tot
            Dm[i, j] = 0.5 * m[i] * mu[j, i] * dg / (gamma[i] * gamma[j])
            Dm[j, i] = -Dm[i, j]
    if not cumulants:
        for i in range(s):
            for j in range(s):
                w = nu[i, j]
                if w == 0.0:
                    continue
                if i == j:
                    zeta[i] += w * cooling_maxwell_self(b[i], alpha[i, i], rb[i])
                else:
                    zeta[i] += w * cooling_maxwell_pair(b[i], b[j], mu[j, i], alpha[i, j], mu[i, j], Dm[i, j], rb[i],
                                                        rb[j], rbij[i, j])
        return True
    A = W2[A_]
    Zc = W2[ZC_]
    rhs = W1[RHS_]
    Z0 = W1[Z0_]
    for k in range(s):
        rhs[k] = 0.0
        Z0[k] = 0.0
        for j in range(s):
            A[k, j] = 0.0
            Zc[k, j] = 0.0
    for i in range(s):
        for j in range(s):
            w = nu[i, j]
            if w == 0.0:
                continue
            if i == j:
                z0, z_c, e0, e_c = homogeneous_self(b[i], alpha[i, i], rb[i])
                Z0[i] += w * z0
                Zc[i, i] += w * z_c
                A[i, i] += w * e_c
                rhs[i] -= w * e0
            else:
                z0, z_i, z_j, e0, e_i, e_j = homogeneous_pair(b[i], b[j], mu[j, i], alpha[i, j], mu[i, j], Dm[i, j],
                                                              rb[i], rb[j], rbij[i, j])
                Z0[i] += w * z0
                Zc[i, i] += w * z_i
                Zc[i, j] += w * z_j
                A[i, i] += w * e_i
                A[i, j] += w * e_j
                rhs[i] -= w * e0
    ok = solve_linear(A, rhs, c, s)
    if not ok:
        for k in range(s):
            c[k] = 0.0
    for i in range(s):
        acc = Z0[i]
        for k in range(s):
            acc += Zc[i, k] * c[k]
        zeta[i] = acc
    return ok


def frequency_scale(m, nu, s):
    """A collision frequency (per n, T = 1) that does not vanish when the cooling rates do."""
    f = 0.0
    for i in range(s):
        for j in range(s):
            f += nu[i, j] * sqrt(1.0 / m[i] + 1.0 / m[j])
    return f


# ------------------------------------------------------------------ two species
def state2(r, m, x, alpha, cumulants, W1, W2, store):
    """Binary homogeneous state at r = ln(T_1/T_2): the scalar specialisation of homogeneous_eval.

    Same pair terms and the same equations (an explicit 2 x 2 solve of the
    fourth-moment equations); returns (zeta_1 - zeta_2)/frequency scale, NaN if
    the cumulant system is singular.  With ``store`` the state (gamma, b, sqrt b,
    c, zeta) is written into W1/W2 for the first-order stage.
    """
    nu = W2[NU_]
    mu = W2[MU_]
    e = exp(r)
    g1 = 1.0 / (x[0] * e + x[1])
    g0 = e * g1
    b0 = 0.5 * m[0] / g0
    b1 = 0.5 * m[1] / g1
    rb0 = sqrt(b0)
    rb1 = sqrt(b1)
    r01 = sqrt(b0 + b1)
    # D_01 = mu_01 b_1 - mu_10 b_0 = m_0 m_1 (T_0 - T_1)/(2 (m_0 + m_1) T_0 T_1), T_0 - T_1 = expm1(r) g1
    D01 = 0.5 * m[0] * mu[1, 0] * expm1(r) * g1 / (g0 * g1)
    c0 = 0.0
    c1 = 0.0
    ok = True
    if not cumulants:
        z0 = nu[0, 0] * cooling_maxwell_self(b0, alpha[0, 0], rb0) + nu[0, 1] * cooling_maxwell_pair(
            b0, b1, mu[1, 0], alpha[0, 1], mu[0, 1], D01, rb0, rb1, r01)
        z1 = nu[1, 1] * cooling_maxwell_self(b1, alpha[1, 1], rb1) + nu[1, 0] * cooling_maxwell_pair(
            b1, b0, mu[0, 1], alpha[0, 1], mu[1, 0], -D01, rb1, rb0, r01)
    else:
        # s0_, s1_: self collisions of species 0, 1; p_: the pair (0, 1), q_: the pair (1, 0)
        s0_z0, s0_z_c, s0_e0, s0_e_c = homogeneous_self(b0, alpha[0, 0], rb0)
        s1_z0, s1_z_c, s1_e0, s1_e_c = homogeneous_self(b1, alpha[1, 1], rb1)
        p_z0, p_z_i, p_z_j, p_e0, p_e_i, p_e_j = homogeneous_pair(b0, b1, mu[1, 0], alpha[0, 1], mu[0, 1], D01, rb0,
                                                                  rb1, r01)
        q_z0, q_z_i, q_z_j, q_e0, q_e_i, q_e_j = homogeneous_pair(b1, b0, mu[0, 1], alpha[0, 1], mu[1, 0], -D01, rb1,
                                                                  rb0, r01)
        a00 = nu[0, 0] * s0_e_c + nu[0, 1] * p_e_i
        a01 = nu[0, 1] * p_e_j
        a10 = nu[1, 0] * q_e_j
        a11 = nu[1, 1] * s1_e_c + nu[1, 0] * q_e_i
        h0 = -(nu[0, 0] * s0_e0 + nu[0, 1] * p_e0)
        h1 = -(nu[1, 1] * s1_e0 + nu[1, 0] * q_e0)
        det = a00 * a11 - a01 * a10
        if abs(det) <= 1e-14 * (abs(a00 * a11) + abs(a01 * a10)):
            ok = False
        else:
            c0 = (h0 * a11 - a01 * h1) / det
            c1 = (a00 * h1 - a10 * h0) / det
        z0 = nu[0, 0] * (s0_z0 + s0_z_c * c0) + nu[0, 1] * (p_z0 + p_z_i * c0 + p_z_j * c1)
        z1 = nu[1, 1] * (s1_z0 + s1_z_c * c1) + nu[1, 0] * (q_z0 + q_z_i * c1 + q_z_j * c0)
    if store:
        W1[G_, 0] = g0
        W1[G_, 1] = g1
        W1[B_, 0] = b0
        W1[B_, 1] = b1
        W1[RB_, 0] = rb0
        W1[RB_, 1] = rb1
        W2[RBIJ_, 0, 1] = r01
        W2[RBIJ_, 1, 0] = r01
        W2[D_, 0, 1] = D01
        W2[D_, 1, 0] = -D01
        W1[C_, 0] = c0
        W1[C_, 1] = c1
        W1[ZETA_, 0] = z0
        W1[ZETA_, 1] = z1
        W1[LOGT_, 0] = r
        W1[LOGT_, 1] = 0.0
    if not ok:
        return np.nan
    return (z0 - z1) / W1[SCALE_, 0]


def residual2(r, m, x, alpha, cumulants, W1, W2):
    """(zeta_1 - zeta_2)/frequency scale at r = ln(T_1/T_2); NaN if the cumulant system is singular.

    Stores the state: the root searches return the last point they evaluated,
    so W1/W2 then hold the state at the root without another evaluation.
    """
    return state2(r, m, x, alpha, cumulants, W1, W2, True)


def _brent(a, fa, bb, fb, m, x, alpha, cumulants, W1, W2, tol, maxit):
    """Brent's method on [a, bb] with fa*fb < 0; returns (root, converged)."""
    cc = a
    fc = fa
    d = bb - a
    e = d
    for _ in range(maxit):
        if fb * fc > 0.0:
            cc = a
            fc = fa
            d = bb - a
            e = d
        if abs(fc) < abs(fb):
            a = bb
            bb = cc
            cc = a
            fa = fb
            fb = fc
            fc = fa
        tol1 = 4.0e-16 * abs(bb) + 0.5 * tol  # relative (the root may be tiny near alpha = 1)
        xm = 0.5 * (cc - bb)
        if abs(xm) <= tol1 or fb == 0.0:
            return bb, True
        if abs(e) >= tol1 and abs(fa) > abs(fb):
            s_ = fb / fa
            if a == cc:
                p = 2.0 * xm * s_
                q = 1.0 - s_
            else:
                q = fa / fc
                r = fb / fc
                p = s_ * (2.0 * xm * q * (q - r) - (bb - a) * (r - 1.0))
                q = (q - 1.0) * (r - 1.0) * (s_ - 1.0)
            if p > 0.0:
                q = -q
            p = abs(p)
            if 2.0 * p < min(3.0 * xm * q - abs(tol1 * q), abs(e * q)):
                e = d
                d = p / q
            else:
                d = xm
                e = d
        else:
            d = xm
            e = d
        a = bb
        fa = fb
        if abs(d) > tol1:
            bb += d
        else:
            bb += tol1 if xm > 0 else -tol1
        fb = residual2(bb, m, x, alpha, cumulants, W1, W2)
        if not isfinite(fb):
            return bb, False
    return bb, False


#: how far (in ln(T_1/T_2)) the root with cumulants may lie from the Maxwellian one: the physical
#: solution is the continuation of the Maxwellian root; sign changes farther away belong to
#: spurious branches of the linearised cumulant equations (|c_i| >> 1 there)
MAX_CUMULANT_SHIFT = 2.0
#: the largest change of any ln(T_k/T_s) in one Newton iteration of the many-species solver
MAX_NEWTON_STEP = 2.0
#: a full Newton step below this (relative to max(1, |ln T|)) is rounding noise: converged.  The
#: forward-difference Jacobian is good to ~1e-7, so from a step of 1e-9 one more step lands within
#: ~1e-16 of the root; a point with no root has O(1) steps.
NEWTON_STEP_TOL = 1e-9
#: where the line search cannot decrease |F| (noise floor), a Newton step below this still means a
#: root (noise in F of 1e-9 of the rates with a condition number up to 1e3 gives steps ~1e-6); the
#: steps at minima of |F| that are not roots are O(1), far above either side of this threshold
NEWTON_STALL_TOL = 1e-5


def _bracketed_root2(r0, step, reach, m, x, alpha, cumulants, W1, W2):
    """Root of zeta_1 - zeta_2 in r = ln(T_1/T_2): bracket outward from r0 (up to |r - r0| <= reach), then Brent.

    The robust path.  NO_ROOT when no sign change is found within reach, or
    Brent converges onto a pole (|residual| not small) instead of a root.
    """
    f0 = residual2(r0, m, x, alpha, cumulants, W1, W2)
    if not isfinite(f0):
        return r0, NO_ROOT
    if f0 == 0.0:
        return r0, OK
    lo = r0
    flo = f0
    h = step
    for _ in range(60):
        # zeta_1 - zeta_2 grows with T_1/T_2: step towards the sign change
        hi = lo - h if flo > 0 else lo + h
        if abs(hi - r0) > reach:
            hi = r0 - reach if flo > 0 else r0 + reach
        fhi = residual2(hi, m, x, alpha, cumulants, W1, W2)
        if not isfinite(fhi):
            return hi, NO_ROOT
        if fhi * flo <= 0.0:
            if hi < lo:
                a, fa, bb, fb = hi, fhi, lo, flo
            else:
                a, fa, bb, fb = lo, flo, hi, fhi
            root, conv = _brent(a, fa, bb, fb, m, x, alpha, cumulants, W1, W2, 1e-300, 300)
            fr = residual2(root, m, x, alpha, cumulants, W1, W2)
            if not conv or not isfinite(fr) or abs(fr) > 1e-8:
                return root, NO_ROOT  # converged onto a pole of the cumulant solution, not a root
            return root, OK
        if abs(hi - r0) >= reach:
            return hi, NO_ROOT
        lo = hi
        flo = fhi
        h = h * 2.0
    return lo, NO_ROOT


def _secant2(r0, f0, r1, tol, tol_abs, m, x, alpha, cumulants, W1, W2):
    """Secant iteration from (r0, f0) and r1; returns (root, ok, last slope).

    Fast path only: gives up (ok = False) on a non-finite residual, a secant
    slope that is not positive (the physical root is a crossing from below), a
    step longer than 1 in ln(T_1/T_2) or 20 iterations; the caller then falls
    back to bracketing.  Converged when the next step is below
    ``tol * |r| + tol_abs`` (relative: near the elastic limit the root is tiny
    and every output depends on it through T_i - T_j), or when consecutive
    residuals are equal at a point where the step is already below 1e-10 |r|
    (the residual's rounding floor).  The returned point is the last one
    evaluated.
    """
    slope = 0.0
    for _ in range(20):
        f1 = residual2(r1, m, x, alpha, cumulants, W1, W2)
        if not isfinite(f1):
            return r1, False, slope
        if f1 == 0.0:
            return r1, True, slope
        if f1 == f0:
            return r1, abs(r1 - r0) <= 1e-10 * abs(r1), slope
        slope = (f1 - f0) / (r1 - r0)
        step = -f1 / slope
        if abs(step) > 1.0 or slope <= 0.0:
            return r1, False, slope
        if abs(step) <= tol * abs(r1) + tol_abs:
            return r1, True, slope
        r0 = r1
        f0 = f1
        r1 = r1 + step
    return r1, False, slope


def root2(m, x, alpha, cumulants, W1, W2):
    """ln(T_1/T_2) of the homogeneous state of a binary mixture, and a status.

    zeta_1 - zeta_2 increases with r.  The Maxwellian problem (c = 0) first - to
    1e-13 relative when it is the answer, roughly (1e-2) when it only starts the
    problem with cumulants - then secant steps on the latter.  Where the secant fails,
    or lands farther than 0.5 from the Maxwellian root, the robust path takes
    over: the Maxwellian root to full accuracy, then outward bracketing and
    Brent with a pole check.
    """
    f0 = residual2(0.0, m, x, alpha, False, W1, W2)
    if not isfinite(f0):
        return 0.0, NO_ROOT
    # a start for the problem with cumulants needs ~1e-2 absolute; the answer 1e-13 relative
    tol, tol_abs = (0.0, 1e-2) if cumulants else (1e-13, 1e-300)
    rm, ok, slope = _secant2(0.0, f0, -0.1 if f0 > 0 else 0.1, tol, tol_abs, m, x, alpha, False, W1, W2)
    if ok and not cumulants:
        return rm, OK
    if ok:
        fc = residual2(rm, m, x, alpha, True, W1, W2)
        if isfinite(fc):
            rc, okc, _ = _secant2(rm, fc, rm - fc / slope, 1e-13, 1e-300, m, x, alpha, True, W1, W2)
            if okc and abs(rc - rm) < 0.5:
                return rc, OK
    # robust path (60: T_1/T_2 beyond e^60 is not a number anyone needs)
    rm, st = _bracketed_root2(0.0, 0.25, 60.0, m, x, alpha, False, W1, W2)
    if st != OK or not cumulants:
        return rm, st
    return _bracketed_root2(rm, 0.05, MAX_CUMULANT_SHIFT, m, x, alpha, True, W1, W2)


def solve2(m, x, alpha, cumulants, W1, W2):
    """The binary homogeneous state into W1/W2 (root2 ends on an evaluation at its root); returns the status."""
    r, st = root2(m, x, alpha, cumulants, W1, W2)
    if st == OK and W1[LOGT_, 0] != r:  # defensive: every path of root2 ends at r; re-evaluate if not
        state2(r, m, x, alpha, cumulants, W1, W2, True)
    return st


# ---------------------------------------------------------------- many species
def residual_n(logt, m, x, alpha, s, cumulants, W1, W2, F):
    """Residuals F_k = (zeta_k - zeta_s)/scale, k < s; returns (norm, sum_k |zeta_k|/scale); norm inf if singular."""
    ok = homogeneous_eval(logt, m, x, alpha, s, cumulants, W1, W2)
    zeta = W1[ZETA_]
    scale = W1[SCALE_, 0]
    norm = 0.0
    size = 0.0
    for k in range(s):
        size += abs(zeta[k]) / scale
    for k in range(s - 1):
        F[k] = (zeta[k] - zeta[s - 1]) / scale
        norm += F[k] * F[k]
    if not ok:
        return np.inf, size
    return sqrt(norm), size


def root_n(m, x, alpha, s, cumulants, W1, W2):
    """Damped Newton in ln(T_k/T_s), k < s, with a forward-difference Jacobian; returns a status.

    The log-temperatures are left in W1[LOGT_] (start: whatever is there).  Steps are
    bounded by MAX_NEWTON_STEP (trust region) and damped by a backtracking line search
    on |F|.  Stop criteria - chosen so that the decision does not depend on rounding
    noise, which differs between the plain-Python and the compiled engine (libm ``exp``,
    ``pow``): the residual |F| of a converged root sits at a rounding floor that can be
    1e-9 of the cooling rates (they cancel terms much larger than themselves), so it is
    used only for the clear-cut case (|F| <= 1e-14 of the rates); otherwise the *Newton
    step* decides:

    * a full Newton step below NEWTON_STEP_TOL (relative to max(1, |ln T|)) is at the
      noise level: it is taken and the iteration has converged (quadratic convergence
      puts the point at the rounding floor);
    * a line search that finds no decrease means the residual is noise-dominated: a
      root if the Newton step is below NEWTON_STALL_TOL, otherwise no root (a minimum
      of |F| that is not a zero has O(1) Newton steps).
    """
    logt = W1[LOGT_]
    F = W1[F_]
    Fp = W1[FP_]
    trial = W1[TRIAL_]
    dl = W1[DL_]
    J = W2[J_]
    logt[s - 1] = 0.0
    fn, size = residual_n(logt, m, x, alpha, s, cumulants, W1, W2, F)
    if not isfinite(fn):
        return NO_ROOT
    k = s - 1
    for _ in range(100):
        if fn <= 1e-14 * size:
            return OK
        for q in range(k):
            h = 1e-7 * max(1.0, abs(logt[q]))
            for p in range(s):
                trial[p] = logt[p]
            trial[q] += h
            residual_n(trial, m, x, alpha, s, cumulants, W1, W2, Fp)
            for p in range(k):
                J[p, q] = (Fp[p] - F[p]) / h
        for p in range(k):
            Fp[p] = -F[p]
        if not solve_linear(J, Fp, dl, k):
            return NO_ROOT
        big_step = 0.0
        big = 1.0
        for p in range(k):
            big_step = max(big_step, abs(dl[p]))
            big = max(big, abs(logt[p]))
        if big_step <= NEWTON_STEP_TOL * big:  # at the noise level: take it, converged
            for p in range(k):
                logt[p] += dl[p]
            fn, size = residual_n(logt, m, x, alpha, s, cumulants, W1, W2, F)
            return OK if isfinite(fn) else NO_ROOT
        # trust region: at most MAX_NEWTON_STEP in any ln(T_k/T_s) per iteration (a far-off Newton
        # step overflows exp and leaves the basin of the physical root)
        shrink = 1.0
        if big_step > MAX_NEWTON_STEP:
            shrink = MAX_NEWTON_STEP / big_step
        lam = 1.0
        accepted = False
        for _ls in range(30):
            for p in range(k):
                trial[p] = logt[p] + lam * shrink * dl[p]
            trial[s - 1] = 0.0
            ft, _ = residual_n(trial, m, x, alpha, s, cumulants, W1, W2, Fp)
            if isfinite(ft) and ft < (1.0 - 1e-4 * lam) * fn:
                accepted = True
                break
            lam *= 0.5
        if not accepted:
            # the residual is noise-dominated: a root only if Newton says it is next to one
            fn, size = residual_n(logt, m, x, alpha, s, cumulants, W1, W2, F)
            return OK if big_step <= NEWTON_STALL_TOL * big else NO_ROOT
        for p in range(s):
            logt[p] = trial[p]
        fn, size = residual_n(logt, m, x, alpha, s, cumulants, W1, W2, F)
    return NO_CONVERGENCE
