"""A 50-digit reference solver on the mpmath rendering of the generated expressions.

Same equations as the kernel (homogeneous state (35) with the fourth-moment
equations, (46), (50), (36)), but every number is an mpmath float with 50
digits, the root is found by a bounded Newton iteration (`_newton`) from the float solution, and the
pair terms come from ``granvisc._generated.pairs_mp`` (the same SymPy
expressions as the float code, printed with exact rational constants).  The contact
values are not the library's: for the default model they are (51) as transcribed here
(`contact_51`), so a wrong chi_ij in granvisc.contact shows as a difference.  The
difference between this and the float kernel is rounding error of the float
evaluation, which is what the stress tests bound.
"""

import mpmath

from granvisc._generated import pairs_mp as Q

DPS = 50


def contact_51(phi, x, d):
    """(51) at DPS digits, transcribed from the paper (not from granvisc.contact):
    chi_ij = 1/(1-phi) + (3/2) beta/(1-phi)^2 q + (1/2) beta^2/(1-phi)^3 q^2, q = sigma_i sigma_j/sigma_ij,
    sigma_ij = (sigma_i + sigma_j)/2, beta = (pi/6) sum_k n_k sigma_k^2 = phi sum x sigma^2 / sum x sigma^3."""
    s = len(x)
    beta = phi * mpmath.fsum(x[k] * d[k] ** 2 for k in range(s)) / mpmath.fsum(x[k] * d[k] ** 3 for k in range(s))
    out = [[None] * s for _ in range(s)]
    for i in range(s):
        for j in range(s):
            q = d[i] * d[j] / ((d[i] + d[j]) / 2)
            out[i][j] = 1 / (1 - phi) + mpmath.mpf(3) / 2 * beta * q / (1 - phi) ** 2 + beta**2 * q**2 / (2 * (1 - phi) ** 3)
    return out


def _state(logt, m, x, sig, chi, alpha, cumulants):
    s = len(m)
    e = [mpmath.exp(v) for v in logt]
    tot = mpmath.fsum(x[k] * e[k] for k in range(s))
    g = [e[k] / tot for k in range(s)]
    b = [m[k] / (2 * g[k]) for k in range(s)]
    nu = [[x[j] * sig[i][j] ** 2 * chi[i][j] for j in range(s)] for i in range(s)]
    Z0 = [mpmath.mpf(0)] * s
    Zc = [[mpmath.mpf(0)] * s for _ in range(s)]
    A = mpmath.zeros(s, s)
    rhs = mpmath.zeros(s, 1)
    for i in range(s):
        for j in range(s):
            if nu[i][j] == 0:
                continue
            mu_ji = m[j] / (m[i] + m[j])
            z0, zi, zj = Q.cooling_rate_pair(b[i], b[j], mu_ji, alpha[i][j])
            e0, ei, ej = Q.cumulant_equation_pair(b[i], b[j], mu_ji, alpha[i][j])
            Z0[i] += nu[i][j] * z0
            Zc[i][i] += nu[i][j] * zi
            Zc[i][j] += nu[i][j] * zj
            A[i, i] += nu[i][j] * ei
            A[i, j] += nu[i][j] * ej
            rhs[i] -= nu[i][j] * e0
    c = list(mpmath.lu_solve(A, rhs)) if cumulants else [mpmath.mpf(0)] * s
    zeta = [Z0[i] + mpmath.fsum(Zc[i][k] * c[k] for k in range(s)) for i in range(s)]
    return g, b, c, zeta, nu


def _newton(F, start, size):
    """Newton's method in ln(T_k/T_s) at DPS digits, from the float root; raises if it does not converge.

    Not ``mpmath.findroot``: its multidimensional Newton halves a damping factor until the
    iterate stops changing, which never happens at a start of exactly 0 (alpha = 1, equal
    temperatures) when the residual there is already 50-digit rounding noise, and it hung CI.
    Here every loop is bounded.  The Jacobian is a forward difference with step 1e-25
    (truncation and rounding errors both ~1e-25 relative, so each step gains ~25 digits).
    Converged when the residual is below 10^-(DPS-5) of the size of the cooling rates' terms
    (the collision frequencies: near alpha = 1 the rates themselves are O(1 - alpha) and the
    root O(1 - alpha), so this still fixes the root to ~40 digits relative), or the step
    below 10^-(DPS-10) of the iterate.
    """
    k = len(start)
    l = mpmath.matrix(start)
    noise = mpmath.mpf(10) ** (5 - DPS) * size(list(l))
    f = mpmath.matrix(F(*l))
    for _ in range(40):
        if mpmath.norm(f) <= noise:
            return list(l)
        J = mpmath.zeros(k, k)
        for q in range(k):
            h = mpmath.mpf(10) ** -25 * max(1, abs(l[q]))
            lq = l.copy()
            lq[q] += h
            fq = mpmath.matrix(F(*lq))
            for p in range(k):
                J[p, q] = (fq[p] - f[p]) / h
        step = mpmath.lu_solve(J, -f)
        lam = mpmath.mpf(1)
        for _damp in range(40):
            trial = l + lam * step
            ft = mpmath.matrix(F(*trial))
            if mpmath.norm(ft) < mpmath.norm(f):
                break
            lam /= 2
        else:
            raise RuntimeError("50-digit Newton: no descent from %s" % (list(l),))
        l, f = trial, ft
        if lam == 1 and mpmath.norm(step) <= mpmath.mpf(10) ** (10 - DPS) * max(1, mpmath.norm(l)):
            return list(l)
    raise RuntimeError("50-digit Newton did not converge from %s" % (start,))


def solve(mix_point, r_float, thermostat="driven", cumulants=True):
    """Outputs at 50 digits for one point of a Mixture, starting the root search at the float state.

    ``r_float``: the float solution's gamma (s,), used for the starting point.
    Returns a dict of mpmath numbers (eta, eta_kinetic, eta_collisional, zeta, pressure, gamma, c).
    """
    with mpmath.workdps(DPS):
        s = mix_point.s
        mp = mpmath.mpf
        m = [mp(float(v)) for v in mix_point.masses.reshape(s)]
        x = [mp(float(v)) for v in mix_point.fractions.reshape(s)]
        d = [mp(float(v)) for v in mix_point.diameters.reshape(s)]
        alpha = [[mp(float(v)) for v in row] for row in mix_point.alpha_ij.reshape(s, s)]
        phi = mp(float(mix_point.phi.reshape(-1)[0]))
        sig = [[(d[i] + d[j]) / 2 for j in range(s)] for i in range(s)]
        chi = contact_51(phi, x, d) if getattr(mix_point.contact_model, "__name__", "") == "carnahan_starling" else \
            [[mp(float(v)) for v in row] for row in mix_point.chi.reshape(s, s)]
        n = phi / (mpmath.pi / 6 * mpmath.fsum(x[k] * d[k] ** 3 for k in range(s)))
        kappa = 1 if thermostat == "driven" else 0
        g0 = [mp(float(v)) for v in r_float]
        start = [mpmath.log(g0[k] / g0[-1]) for k in range(s - 1)]

        def F(*l):
            logt = list(l) + [mp(0)]
            zeta = _state(logt, m, x, sig, chi, alpha, cumulants)[3]
            return [zeta[k] - zeta[-1] for k in range(s - 1)]

        def size(l):  # the scale of the terms of the cooling rates: rounding noise is 10^-DPS of it
            g, b, c, zeta, nu = _state(list(l) + [mp(0)], m, x, sig, chi, alpha, cumulants)
            return mpmath.fsum(abs(z) for z in zeta) + mpmath.fsum(nu[i][j] for i in range(s) for j in range(s))

        logt = (_newton(F, start, size) if s > 1 else []) + [mp(0)]
        g, b, c, zeta, nu = _state(logt, m, x, sig, chi, alpha, cumulants)
        zmix = mpmath.fsum(x[i] * g[i] * zeta[i] for i in range(s))
        ref_a, ref_b = mix_point.reference
        nu_ref = mpmath.sqrt(mpmath.pi) * sig[ref_a][ref_b] ** 2 * mpmath.sqrt(2 * (1 / m[ref_a] + 1 / m[ref_b]))
        tau = mpmath.zeros(s, s)
        rhs = mpmath.zeros(s, 1)
        for i in range(s):
            rhs[i] = 1 / g[i]
        kco = [mp(0)] * s
        bulk = mp(0)
        p_c = mp(0)
        for i in range(s):
            for j in range(s):
                mu_ji = m[j] / (m[i] + m[j])
                a = alpha[i][j]
                t0, _, tj = Q.tau_first_slot_pair(b[i], b[j], mu_ji, a)
                tau[i, i] += nu[i][j] * (t0 + tj * c[j])
                t0, ti, _ = Q.tau_second_slot_pair(b[i], b[j], mu_ji, a)
                tau[i, j] += nu[i][j] * (t0 + ti * c[i])
                rhs[i] -= n * x[j] * sig[i][j] ** 3 * chi[i][j] * Q.lambda_pair(b[i], b[j], mu_ji, a) / g[i]
                ki, kj, k0, kci, kcj = Q.collisional_viscosity_pair(b[i], b[j], mu_ji, a)
                pre = chi[i][j] * sig[i][j] ** 3 * (1 + a)
                kco[i] += pre * x[j] * ki
                kco[j] += pre * x[i] * kj
                bulk += pre * m[i] * mu_ji * sig[i][j] * x[i] * x[j] * (k0 + kci * c[i] + kcj * c[j])
                p_c += n * pre * m[i] * mu_ji * x[i] * x[j] * Q.pressure_pair(b[i], b[j], mu_ji, a)
        for i in range(s):
            tau[i, i] -= (1 + kappa) * zmix / 2
        X = mpmath.lu_solve(tau, rhs)
        eta_i = [x[i] * g[i] ** 2 * X[i] * nu_ref for i in range(s)]
        eta_k = mpmath.fsum(eta_i)
        eta_c = n * mpmath.fsum(kco[i] * eta_i[i] for i in range(s)) + n * n * bulk * nu_ref
        return {
            "eta": eta_k + eta_c,
            "eta_kinetic": eta_k,
            "eta_collisional": eta_c,
            "zeta": zmix / nu_ref,
            "pressure": 1 + p_c,
            "gamma": g,
            "c": c,
        }
