"""The ESMC collision stage (Section V): candidates, acceptance, scattering (67)-(68), transfer (70).

For every ordered pair of species (i, j) (the loop "for i = 1, 2 and
j = 1, 2" of Section V, here for any number of species) a step draws

.. math::
    \\tfrac12 N_i\\,\\omega^{(ij)}_{\\max}\\Delta t

candidate pairs (the fractional part is carried to the next step), *k* from
species *i* and :math:`\\ell \\ne k` from species *j*, each with a random unit vector
:math:`\\hat\\sigma` (uniform on the sphere).  With the relative velocity in the
Lagrangian frame

.. math::
    g_{k\\ell} = V_k - V_\\ell - a\\sigma_{ij}\\hat\\sigma_y\\hat x

the candidate is accepted with probability
:math:`\\Theta(g\\cdot\\hat\\sigma)\\,\\omega_{k\\ell}/\\omega_{\\max}`,
:math:`\\omega_{k\\ell} = 4\\pi\\sigma_{ij}^2 n_j\\chi_{ij}|g\\cdot\\hat\\sigma|` (the
Enskog rate: the Boltzmann one raised by :math:`\\chi_{ij}`; the OCR text drops
the factor, the paper's text says it is there).  If
:math:`\\omega_{k\\ell} > \\omega_{\\max}` the candidate is accepted and the bound raised
to :math:`\\omega_{k\\ell}` (Section V).

Normalisation of the ordered loop.  The loop (i, j) produces on average
:math:`\\tfrac12 N_i n_j\\chi_{ij}\\pi\\sigma_{ij}^2\\langle g\\rangle\\Delta t` collisions, since
:math:`\\langle\\Theta(g\\cdot\\hat\\sigma)4\\pi|g\\cdot\\hat\\sigma|\\rangle_{\\hat\\sigma} = \\pi g`.  For
i = j this is the number of distinct like pairs that collide.  For i != j the
loops (i, j) and (j, i) give :math:`\\tfrac12 N_in_j + \\tfrac12 N_jn_i = N_in_j` (because
:math:`N_i/N_j = n_i/n_j`), the number of unlike collisions; both partners are
updated in each, so nothing is counted twice.

Scattering, (67)-(68):
:math:`V_k \\to V_k - \\mu_{ji}(1+\\alpha_{ij})(g\\cdot\\hat\\sigma)\\hat\\sigma`,
:math:`V_\\ell \\to V_\\ell + \\mu_{ij}(1+\\alpha_{ij})(g\\cdot\\hat\\sigma)\\hat\\sigma`.

Collisional transfer, (70).  An accepted collision moves the momentum
:math:`\\Delta p = \\mu_{ij}m_j(1+\\alpha_{ij})(g\\cdot\\hat\\sigma)\\hat\\sigma` over the distance
:math:`\\sigma_{ij}\\hat\\sigma` (from *k* to :math:`\\ell`, which sits at
:math:`r_k+\\sigma_{ij}\\hat\\sigma`), so

.. math::
    P^c = \\frac{n}{N\\Delta t}\\sum^\\dagger \\mu_{ij}m_j\\sigma_{ij}(1+\\alpha_{ij})
          (g\\cdot\\hat\\sigma)\\hat\\sigma\\hat\\sigma

with each collision counted once.  The printed (70) has :math:`n/(2N\\Delta t)`; that
factor 1/2 is right only if the dagger sum counts each collision twice (once
from each partner).  With the ordered loop above, counting once,
:math:`n/(N\\Delta t)` is what reproduces (22) and the equilibrium pressure (36)
(test: ``test_equilibrium_pressure_is_eq_36_*`` in ``tests/esmc/test_esmc_validation.py``).

Two estimators of :math:`P^c` are accumulated: the literal sum (70) over accepted
collisions, and its Rao-Blackwellisation, the sum over all candidates of the
acceptance probability times the transfer the candidate would make.  Both have
the same expectation (the acceptance decision is averaged out given the
state); the second has much less noise because only a few percent of the
candidates are accepted.  The same is done for the energy dissipated,
:math:`(1-\\alpha_{ij}^2)\\tfrac12 m_im_j/(m_i+m_j)(g\\cdot\\hat\\sigma)^2` per collision, which gives
:math:`\\zeta` (23).

Hard disks (d = 2, ``dim = 2``).  The same stage in the x-y plane: :math:`\\hat\\sigma` uniform on
the circle, the rate :math:`\\omega_{k\\ell} = 2\\pi\\sigma_{ij}n_j\\chi_{ij}|g\\cdot\\hat\\sigma|`
(``PR_RATE`` is :math:`S_d\\sigma_{ij}^{d-1}n_j\\chi_{ij}` with the full solid angle :math:`S_3 = 4\\pi`,
:math:`S_2 = 2\\pi`, :mod:`esmc.state`), so that
:math:`\\langle\\Theta(g\\cdot\\hat\\sigma)2\\pi|g\\cdot\\hat\\sigma|\\rangle_{\\hat\\sigma} = 2g` and the loop (i, j)
produces :math:`\\tfrac12 N_in_j\\chi_{ij}\\,2\\sigma_{ij}\\langle g\\rangle\\Delta t` collisions, the Enskog
collision frequency of disks (the hemisphere integral :math:`\\int d\\hat\\sigma\\,\\Theta(\\hat\\sigma\\cdot\\hat g)
\\hat\\sigma\\cdot\\hat g = \\pi^{(d-1)/2}/\\Gamma((d+1)/2)` is :math:`\\pi` for d = 3 and 2 for d = 2).  The
shear shift :math:`a\\sigma_{ij}\\hat\\sigma_y`, the scattering rules and the transfer (70), with
:math:`n/(N\\Delta t)` in units of an area density, are unchanged: :math:`P^c` then carries
:math:`n\\sigma_{ij}\\cdot\\sigma_{ij}^{d-1}n_j\\chi_{ij} \\propto \\sigma_{ij}^d`.  The velocities keep
three components; the third is zero throughout.

Cost: a candidate reads two particles and draws four or five random numbers;
an accepted one also writes the two particles and updates their moment sums.
Nothing here is O(N).
"""

from __future__ import annotations

import numpy as np

from ._numba import jit
from .layout import (
    A_CLIP,
    A_D2,
    A_D2RB,
    A_NBOUND,
    A_NCAND,
    A_NCOLL,
    A_PC,
    A_PC70,
    A_TOUCH,
    MEAS_LITERAL,
    MEAS_MOM4,
    MEAS_PC,
    MEAS_ZETA,
    PR_DISS,
    PR_ELL,
    PR_MRED,
    PR_MUIJ,
    PR_MUJI,
    PR_OPA,
    PR_RATE,
)
from .measure import add_particle, add_particle2
from .rng import to_unit, xo_next

# The pair constants (PR_*) and the accumulators (A_*) are laid out in esmc.layout.


#: Bounds :math:`g_{\max}` on :math:`g\cdot\hat\sigma` in thermal standard deviations
#: :math:`\sqrt{T(1/m_i+1/m_j)}` (the standard deviation of :math:`g\cdot\hat\sigma` for a random
#: direction and Maxwellian velocities): the initial bounds at :math:`T(0)`
#: (:func:`esmc.state.build_system` reads it at each call), and the bounds are retuned to this many at
#: rebases (:func:`esmc.advance.retune_bounds`, fixed when the kernel is compiled).  5 standard
#: deviations: a Maxwellian candidate exceeds it with probability 3e-7 (then the bound is raised,
#: Section V), and the acceptance rate is about 0.4/5 = 8 %.
BOUND_SIGMAS = 5.0

_U32 = np.uint64(32)
_LO32 = np.uint64(0xFFFFFFFF)
#: 2**-31: maps a 32-bit integer + 1/2 to (0, 2).
INV31 = 1.0 / 2147483648.0

#: Candidates drawn ahead (random numbers and a first touch of the two
#: particles) before they are processed in order: the loads of a batch are
#: independent, so their cache misses overlap (memory-level parallelism).
#: The decisions are taken in the second pass with the current velocities,
#: so the batching changes nothing but the speed.
BATCH = 32



# ---- the steps of the stage, one function each (Numba inlines them into collide) ----------------


@jit
def pair_draws(pair, carry, i, j, ni, gm, dt):
    """Number of draws of the ordered pair (i, j) in this step; the fractional part is carried.

    :math:`\\tfrac12 N_i\\omega_{\\max}\\Delta t` candidates (Section V), two per draw, with
    :math:`\\omega_{\\max} = ` ``PR_RATE`` :math:`g_{\\max}`; ``carry[i, j]`` is updated.
    """
    # (1/2) N_i omega_max dt candidates = (1/4) N_i omega_max dt draws
    x = 0.25 * ni * pair[i, j, PR_RATE] * gm * dt + carry[i, j]
    nd = int(x)
    carry[i, j] = x - nd
    return nd


@jit
def random_axis(s0, s1, s2, s3, planar):
    """A random unit vector :math:`\\hat\\sigma`, uniform on the sphere (or on the circle in the x-y plane).

    Returns ``(ex, ey, ez, s0, s1, s2, s3)``: the vector and the advanced xoshiro256** state.
    """
    # a point (u1, u2) uniform in the unit disk by rejection, two
    # 32-bit uniforms per word (resolution 2**-32 on the axis components)
    while True:
        r, s0, s1, s2, s3 = xo_next(s0, s1, s2, s3)
        u1 = (np.float64(r >> _U32) + 0.5) * INV31 - 1.0
        u2 = (np.float64(r & _LO32) + 0.5) * INV31 - 1.0
        q = u1 * u1 + u2 * u2
        if q < 1.0:
            break
    if planar:
        # uniform on the circle: the doubled polar angle of (u1, u2), (cos 2t, sin 2t);
        # q > 0 always (u1, u2 are odd multiples of 2**-32)
        iq = 1.0 / q
        return (u1 * u1 - u2 * u2) * iq, 2.0 * u1 * u2 * iq, 0.0, s0, s1, s2, s3
    # uniform on the sphere (Marsaglia 1972)
    f = 2.0 * np.sqrt(1.0 - q)
    return u1 * f, u2 * f, 1.0 - 2.0 * q, s0, s1, s2, s3


@jit
def draw_candidates(U, nb, oi, oj, uni, unl, same, planar, s0, s1, s2, s3, bk, bl, bx, by, bz, bu, touch):
    """Candidate selection for one batch: ``nb`` draws (k, l, :math:`\\hat\\sigma`, u) into ``bk`` ... ``bu``.

    *k* is uniform in species *i* (``oi``, ``uni`` particles), *l* uniform in species *j*
    (``oj``, ``unl`` candidates; ``same``: the other particles of species *i*), and *u* the
    uniform number of the acceptance.  The x velocities of the two particles are read
    (first touch, added to ``touch``) so that their cache misses overlap.  Returns
    ``(touch, s0, s1, s2, s3)``.
    """
    for b in range(nb):
        # both particle indices from one 64-bit word: top and bottom 32 bits,
        # scaled by multiply-shift (Lemire); non-uniformity <= N/2**32 (< 1e-4)
        r, s0, s1, s2, s3 = xo_next(s0, s1, s2, s3)
        kk = np.int64(((r >> _U32) * uni) >> _U32)
        ll = np.int64(((r & _LO32) * unl) >> _U32)
        if same and ll >= kk:
            ll += 1
        k = oi + kk
        l = oj + ll
        bx[b], by[b], bz[b], s0, s1, s2, s3 = random_axis(s0, s1, s2, s3, planar)
        r, s0, s1, s2, s3 = xo_next(s0, s1, s2, s3)
        bk[b] = k
        bl[b] = l
        bu[b] = to_unit(r)
        touch += U[k, 0] + U[l, 0]
    return touch, s0, s1, s2, s3


@jit
def approach_speeds(U, k, l, ex, ey, ez, lam, gam, shift):
    """:math:`g_\\pm = g(\\pm\\hat\\sigma)\\cdot(\\pm\\hat\\sigma)`, clipped at 0, of the draw's two candidates.

    :math:`g_{k\\ell} = V_k - V_\\ell - a\\sigma_{ij}\\hat\\sigma_y\\hat x` (Section V) with :math:`V = SU`;
    ``shift`` is :math:`a\\sigma_{ij}`.
    """
    dux = U[k, 0] - U[l, 0]
    duy = U[k, 1] - U[l, 1]
    duz = U[k, 2] - U[l, 2]
    # c.sigma with c = V_k - V_l, and the shift: g(+-s).(+-s) = +-c.s - a sigma_ij s_x s_y
    cs = lam * ((dux - gam * duy) * ex + duy * ey + duz * ez)
    sh = shift * ex * ey
    return max(cs - sh, 0.0), max(-cs - sh, 0.0)


@jit
def rao_blackwell_transfer(w, ex, ey, ez, rb0, rb1, rb2, rb3, rb4, rb5):
    """Add ``w`` :math:`\\hat\\sigma\\hat\\sigma` (xx yy zz xy xz yz) to the Rao-Blackwellised (70) sums."""
    rb0 += w * ex * ex
    rb1 += w * ey * ey
    rb2 += w * ez * ez
    rb3 += w * ex * ey
    rb4 += w * ex * ez
    rb5 += w * ey * ez
    return rb0, rb1, rb2, rb3, rb4, rb5


@jit
def rao_blackwell_dissipation(diss, pp, pn, gp, gn):
    """Expected loss of :math:`\\sum mV^2` of the draw: :math:`\\sum_\\pm p_\\pm (1-\\alpha_{ij}^2)m_{ij}g_\\pm^2` (23)."""
    return diss * (min(pp, 1.0) * gp * gp + min(pn, 1.0) * gn * gn)


@jit
def accepted_candidate(u, pp, pn, gp, gn):
    """Acceptance: ``(g, side)`` of the candidate the uniform ``u`` accepts, ``(0, 0)`` if none.

    The first candidate (``side = +1``) is accepted if :math:`u < p_+`, the second (``-1``) if
    :math:`p_+ \\le u < p_+ + p_-` (see :func:`collide`).
    """
    if u >= pp + pn:
        return 0.0, 0.0
    if u < pp:
        return gp, 1.0
    return gn, -1.0


@jit
def scatter(U, sums, pair, i, j, k, l, ex, ey, ez, sg, gsel, il, gam, do_m4):
    """Scattering rules (67)-(68) of the accepted candidate along ``sg`` :math:`\\hat\\sigma`, applied through :math:`S^{-1}`.

    Updates the velocities of *k* (species *i*) and *l* (species *j*) and the moment sums.
    """
    ukx = U[k, 0]
    uky = U[k, 1]
    ukz = U[k, 2]
    ulx = U[l, 0]
    uly = U[l, 1]
    ulz = U[l, 2]
    muji = pair[i, j, PR_MUJI]
    muij = pair[i, j, PR_MUIJ]
    opa = pair[i, j, PR_OPA]
    jmp = sg * opa * gsel
    wx = il * (ex + gam * ey)
    wy = il * ey
    wz = il * ez
    ck = muji * jmp
    cl = muij * jmp
    nkx = ukx - ck * wx
    nky = uky - ck * wy
    nkz = ukz - ck * wz
    nlx = ulx + cl * wx
    nly = uly + cl * wy
    nlz = ulz + cl * wz
    U[k, 0] = nkx
    U[k, 1] = nky
    U[k, 2] = nkz
    U[l, 0] = nlx
    U[l, 1] = nly
    U[l, 2] = nlz
    if do_m4:
        add_particle(sums, i, ukx, uky, ukz, -1.0)
        add_particle(sums, i, nkx, nky, nkz, 1.0)
        add_particle(sums, j, ulx, uly, ulz, -1.0)
        add_particle(sums, j, nlx, nly, nlz, 1.0)
    else:
        add_particle2(sums, i, ukx, uky, ukz, -1.0)
        add_particle2(sums, i, nkx, nky, nkz, 1.0)
        add_particle2(sums, j, ulx, uly, ulz, -1.0)
        add_particle2(sums, j, nlx, nly, nlz, 1.0)


@jit
def literal_transfer(acc, t, ex, ey, ez):
    """Add one accepted collision's transfer ``t`` :math:`\\hat\\sigma\\hat\\sigma` to the literal (70) sums (even in the side)."""
    acc[A_PC70 + 0] += t * ex * ex
    acc[A_PC70 + 1] += t * ey * ey
    acc[A_PC70 + 2] += t * ez * ez
    acc[A_PC70 + 3] += t * ex * ey
    acc[A_PC70 + 4] += t * ex * ez
    acc[A_PC70 + 5] += t * ey * ez


@jit
def collide(U, off, pair, lam, gam, a, dt, sqrt_t, carry, wmax, sums, rng, acc, flags, dim):
    """Run the collision stage of one step for one replica.

    Each *draw* is a pair (k, l) and a random axis :math:`\\pm\\hat\\sigma`; it stands for the
    two candidates :math:`(k, \\ell, \\hat\\sigma)` and :math:`(k, \\ell, -\\hat\\sigma)` of Section V,
    accepted with the probabilities
    :math:`p_\\pm = \\Theta(g_\\pm)g_\\pm/g_{\\max}`, :math:`g_\\pm = g(\\pm\\hat\\sigma)\\cdot(\\pm\\hat\\sigma)`
    (:math:`\\omega/\\omega_{\\max} = g\\cdot\\hat\\sigma/g_{\\max}`).  With one uniform number *u*, the
    first is accepted if :math:`u < p_+`, the second if :math:`p_+ \\le u < p_+ + p_-`:
    each candidate has exactly its probability of Section V, and the number of
    draws is half the number of candidates, :math:`\\tfrac14 N_i\\omega_{\\max}\\Delta t`.
    (Both :math:`g_\\pm > 0` only when :math:`|c\\cdot\\hat\\sigma| < a\\sigma_{ij}|\\hat\\sigma_x\\hat\\sigma_y|`; then
    the two are exclusive instead of independent, a change of order
    :math:`p_+p_- \\le (a\\sigma_{ij}/g_{\\max})^2`, below 1e-6 here.)  For :math:`a = 0`,
    :math:`g_- = -g_+`: exactly one of the two can collide, and no random number
    is wasted on the half of the sphere where :math:`g\\cdot\\hat\\sigma < 0`.

    The steps, one function each: :func:`pair_draws` (how many draws), :func:`draw_candidates`
    (candidate selection, a batch at a time), :func:`approach_speeds` (:math:`g_\\pm`),
    :func:`rao_blackwell_transfer` and :func:`rao_blackwell_dissipation` (the expected (70) and
    (23) over every candidate), :func:`accepted_candidate` (acceptance), the raise of the bound,
    :func:`scatter` ((67)-(68)), :func:`literal_transfer` ((70) over accepted collisions).

    Parameters
    ----------
    U : ndarray (N, 3)
        Stored velocities; :math:`V = S(\\lambda,\\gamma)U` [velocity].  Updated in place.
    off : ndarray (s+1,) int64
        Species blocks: species *i* is ``U[off[i]:off[i+1]]``.
    pair : ndarray (s, s, NPAIR)
        Pair constants (``PR_*`` of :mod:`esmc.layout`).
    lam, gam : float
        Thermostat scale :math:`\\lambda` [-] and accumulated strain :math:`\\gamma` [-] of S.
    a : float
        Shear rate [1/time].
    dt : float
        Time step [time].
    sqrt_t : float
        :math:`\\sqrt T` at the start of the step; the bounds are ``wmax * sqrt_t``.
    carry : ndarray (s, s)
        Fractional draw counts carried between steps.  Updated.
    wmax : ndarray (s, s)
        Bounds :math:`g_{\\max}` on :math:`g\\cdot\\hat\\sigma` in units of :math:`\\sqrt T` (so that
        :math:`\\omega_{\\max}\\propto\\sqrt T` follows the heating).  Raised when exceeded.
    sums : ndarray (s, NSUM)
        Moment sums of :mod:`esmc.measure`.  Updated for every accepted collision.
    rng : ndarray (4,) uint64
        This replica's xoshiro256** state.  Updated.
    acc : ndarray (NACC,)
        Accumulators (``A_*`` of :mod:`esmc.layout`); added to, not reset.  ``A_NCAND`` counts
        candidates (two per draw).
    flags : int
        Diagnostics to accumulate (``MEAS_*`` bits of :mod:`esmc.layout`): the
        Rao-Blackwellised transfer (``MEAS_PC``) and dissipation (``MEAS_ZETA``)
        over every candidate, the fourth-moment sums (``MEAS_MOM4``), the literal
        sums over accepted collisions (``MEAS_LITERAL``).  The dynamics (which
        candidates are accepted, the velocities, the thermostat's dissipation
        ``A_D2``) does not depend on them, bit for bit.
    dim : int
        Dimension: 3 (spheres: :math:`\\hat\\sigma` uniform on the sphere) or 2 (disks:
        :math:`\\hat\\sigma` uniform on the circle in the x-y plane, :math:`\\hat\\sigma_z = 0`, so
        that the z components of the velocities, zero from the start, stay zero).

    Notes
    -----
    An underestimated bound.  A candidate with :math:`g\\cdot\\hat\\sigma > g_{\\max}` has
    an acceptance probability above 1: it is accepted, and the bound raised to
    its :math:`g\\cdot\\hat\\sigma` (Section V), but the excess probability
    :math:`g\\cdot\\hat\\sigma/g_{\\max} - 1` of that candidate (and of any earlier one of
    the step above the old bound) is lost.  The excess is accumulated in
    ``A_CLIP`` so that the run can report the fraction of the collision rate
    lost this way (:func:`esmc.simulate` warns above 1e-4 of the collisions in
    the measurement window).
    """
    s = off.shape[0] - 1
    planar = dim == 2
    do_pc = (flags & MEAS_PC) != 0
    do_z = (flags & MEAS_ZETA) != 0
    do_m4 = (flags & MEAS_MOM4) != 0
    do_lit = (flags & MEAS_LITERAL) != 0
    s0, s1, s2, s3 = rng[0], rng[1], rng[2], rng[3]
    il = 1.0 / lam
    bk = np.empty(BATCH, dtype=np.int64)
    bl = np.empty(BATCH, dtype=np.int64)
    bx = np.empty(BATCH)
    by = np.empty(BATCH)
    bz = np.empty(BATCH)
    bu = np.empty(BATCH)
    ndraw_tot = ncoll_tot = nbound = 0
    touch = clip = d2 = d2rb = 0.0
    rb0 = rb1 = rb2 = rb3 = rb4 = rb5 = 0.0
    for i in range(s):
        oi = off[i]
        ni = off[i + 1] - oi
        for j in range(s):
            oj = off[j]
            same = i == j
            nl = off[j + 1] - oj - (1 if same else 0)
            shift = a * pair[i, j, PR_ELL]
            opa = pair[i, j, PR_OPA]
            diss = pair[i, j, PR_DISS]
            tfac = pair[i, j, PR_MRED] * pair[i, j, PR_ELL] * opa
            gm = wmax[i, j] * sqrt_t
            igm = 1.0 / gm
            nd = pair_draws(pair, carry, i, j, ni, gm, dt)
            ndraw_tot += nd
            base = 0
            while base < nd:
                nb = min(BATCH, nd - base)
                base += nb
                # pass 1: random numbers of the batch, first touch of the particles
                touch, s0, s1, s2, s3 = draw_candidates(U, nb, oi, oj, np.uint64(ni), np.uint64(nl), same, planar,
                                                        s0, s1, s2, s3, bk, bl, bx, by, bz, bu, touch)
                # pass 2: the candidates in order, with the current velocities
                for b in range(nb):
                    k = bk[b]
                    l = bl[b]
                    ex = bx[b]
                    ey = by[b]
                    ez = bz[b]
                    gp, gn = approach_speeds(U, k, l, ex, ey, ez, lam, gam, shift)
                    pp = gp * igm
                    pn = gn * igm
                    # Rao-Blackwellised transfer and dissipation: sum of p times what acceptance gives
                    if do_pc:
                        w = tfac * (min(pp, 1.0) * gp + min(pn, 1.0) * gn)
                        rb0, rb1, rb2, rb3, rb4, rb5 = rao_blackwell_transfer(w, ex, ey, ez, rb0, rb1, rb2, rb3, rb4, rb5)
                    if do_z:
                        d2rb += rao_blackwell_dissipation(diss, pp, pn, gp, gn)
                    gsel, sg = accepted_candidate(bu[b], pp, pn, gp, gn)
                    if sg == 0.0:
                        continue
                    if gsel > gm:  # omega_kl > omega_max: raise the bound (Section V)
                        clip += gsel * igm - 1.0
                        gm = gsel
                        igm = 1.0 / gm
                        wmax[i, j] = gm / sqrt_t
                        nbound += 1
                    ncoll_tot += 1
                    scatter(U, sums, pair, i, j, k, l, ex, ey, ez, sg, gsel, il, gam, do_m4)
                    if do_lit:
                        literal_transfer(acc, tfac * gsel, ex, ey, ez)
                    # dissipation (the thermostat restores it: always needed)
                    d2 += diss * gsel * gsel
    rng[0], rng[1], rng[2], rng[3] = s0, s1, s2, s3
    acc[A_PC + 0] += rb0
    acc[A_PC + 1] += rb1
    acc[A_PC + 2] += rb2
    acc[A_PC + 3] += rb3
    acc[A_PC + 4] += rb4
    acc[A_PC + 5] += rb5
    acc[A_D2] += d2
    acc[A_D2RB] += d2rb
    acc[A_NCAND] += 2 * ndraw_tot
    acc[A_NCOLL] += ncoll_tot
    acc[A_NBOUND] += nbound
    acc[A_TOUCH] += touch
    acc[A_CLIP] += clip
