"""The simulated system and its state: species blocks, constants, RNG streams, initial Maxwellian.

:class:`System` turns a one-point :class:`granvisc.Mixture` into the numbers
the kernels use; :class:`State` holds everything that changes during a run, as
plain arrays (this is what a checkpoint stores).

Units inside the simulation: masses in units of :math:`m_a` and lengths in
units of :math:`\\sigma_{ab}` (the mixture's reference pair, (60)-(61)), and the
initial temperature :math:`T(0)` such that :math:`\\nu(T(0)) = 1`, so that the time unit
is the initial :math:`1/\\nu` and the shear rate equals the initial :math:`a^*`.  Every
reported number is reduced ((60)-(64): :math:`\\eta^* = \\nu\\eta/nT`, :math:`P^* = P/nT`,
:math:`a^*=a/\\nu`, :math:`\\zeta^*=\\zeta/\\nu`) and does not depend on these choices.

Hard disks.  A mixture with ``dimension = 2`` (:class:`granvisc.Mixture`; 3 for an object without the
attribute) is simulated in the plane: velocities and collision directions in x-y (the arrays keep a
third component, zero throughout), :math:`\\phi` the area fraction,
:math:`n = \\phi/(v_d\\sum_ix_i\\sigma_i^d)` with :math:`v_2 = \\pi/4`, collision rates
:math:`\\propto n_j\\sigma_{ij}^{d-1}\\chi_{ij}`, and the reduced units of the contract,
:math:`\\nu = \\sqrt\\pi n\\sigma_{ab}^{d-1}v_0` ((61) with :math:`\\sigma^2\\to\\sigma^{d-1}`),
:math:`T = \\sum mV^2/(dN)`.

The Boltzmann limit :math:`\\phi = 0`: the Enskog collision operator becomes the
Boltzmann one, :math:`\\chi_{ij} = 1` and no collisional transfer (the shift
:math:`a\\sigma_{ij}\\hat\\sigma_y` and (70) are :math:`O(n\\sigma^3)` in reduced units).  The
kernels then run with a nominal density (only the time unit depends on it)
and transfer length 0.
"""

from __future__ import annotations

import dataclasses
import warnings

import numpy as np

from granvisc.mixture import DIMENSIONS, unit_ball_volume

from . import collide as _collide
from ._numba import pjit, prange
from .layout import CF_A, CF_CREB, CF_DIM, CF_GREB, CF_H, CF_LREB, CF_MEAS, CF_NTOT, CF_NUC, CF_T0, CF_THERMO, NCF
from .layout import IS_STEP, NIST, NST, ST_LAM
from .layout import NPAIR, PR_DISS, PR_ELL, PR_MRED, PR_MUIJ, PR_MUJI, PR_OPA, PR_RATE, PR_W0
from .layout import MEAS_ALL, NSUM, n_series
from .measure import recompute_sums
from .rng import normal_pair, seed_state

__all__ = ["EsmcWarning", "System", "State", "build_system", "new_state", "particle_counts", "DIMENSIONS",
           "BALL_VOLUME", "SPHERE_AREA", "mixture_dimension"]

#: Below this many particles of a species per replica a warning is issued.
FEW_PARTICLES = 50

#: Volume of a ball of unit diameter, :math:`v_d = \\pi^{d/2}/[2^d\\Gamma(d/2+1)]`, by dimension (the
#: dimensions of granvisc.mixture.DIMENSIONS, hard disks and spheres): the solid fraction is
#: :math:`\\phi = n v_d\\sum_i x_i\\sigma_i^d`.
BALL_VOLUME = {d: unit_ball_volume(d) for d in DIMENSIONS}
#: Full solid angle :math:`S_d = 2\\pi^{d/2}/\\Gamma(d/2)` (``PR_RATE`` of :mod:`esmc.collide` is
#: :math:`S_d\\sigma_{ij}^{d-1}n_j\\chi_{ij}`: the candidates' directions are uniform on the whole sphere).
SPHERE_AREA = {3: 4.0 * np.pi, 2: 2.0 * np.pi}


def mixture_dimension(mixture) -> int:
    """The dimension of ``mixture``: its ``dimension`` attribute (3 if it has none), checked to be 2 or 3."""
    d = getattr(mixture, "dimension", 3)
    if isinstance(d, (bool, np.bool_)) or not isinstance(d, (int, np.integer)) or int(d) not in DIMENSIONS:
        raise ValueError(f"the simulation runs in dimension 2 (disks) or 3 (spheres); the mixture has dimension {d!r}")
    return int(d)


class EsmcWarning(UserWarning):
    """Warnings about simulation inputs that are accepted but degrade the result."""


@dataclasses.dataclass(frozen=True)
class System:
    """Constants of one simulated mixture (one parameter point).

    Attributes
    ----------
    s : int
        Number of species.
    counts : ndarray (s,) int64
        Particles per species and replica :math:`N_i`.
    off : ndarray (s+1,) int64
        Species blocks in the particle array.
    masses : ndarray (s,)
        :math:`m_i/m_a` [-].
    pair : ndarray (s, s, NPAIR)
        Pair constants of :mod:`esmc.collide`.
    fractions : ndarray (s,)
        Simulated mole fractions :math:`N_i/N` [-].
    requested_fractions : ndarray (s,)
        The mixture's :math:`x_i` [-].
    n : float
        Number density in :math:`\\sigma_{ab}^{-d}` used for the rates (nominal at phi = 0).
    nu_coef : float
        :math:`\\nu(T) = \\mathtt{nu\\_coef}\\sqrt T` (61), :math:`\\nu = \\sqrt\\pi n\\sigma_{ab}^{d-1}v_0`,
        in simulation units.
    T0 : float
        Initial temperature (:math:`\\nu(T_0) = 1`).
    chi, alpha, sigma : ndarray (s, s)
        :math:`\\chi_{ij}` (from granvisc), :math:`\\alpha_{ij}`, :math:`\\sigma_{ij}/\\sigma_{ab}`.
    phi : float
        Solid fraction (d = 2: area fraction).
    reference : tuple
        The mixture's reference pair (a, b).
    dimension : int
        3 (hard spheres) or 2 (hard disks: planar velocities and collisions).
    """

    s: int
    counts: np.ndarray
    off: np.ndarray
    masses: np.ndarray
    pair: np.ndarray
    fractions: np.ndarray
    requested_fractions: np.ndarray
    n: float
    nu_coef: float
    T0: float
    chi: np.ndarray
    alpha: np.ndarray
    sigma: np.ndarray
    phi: float
    reference: tuple
    dimension: int = 3

    @property
    def N(self) -> int:
        """Particles per replica."""
        return int(self.counts.sum())

    def pair_frequencies(self, T, inv):
        """Collision frequency :math:`\\omega_{ij}` of a particle of *i* with those of *j* [1/time], shape (s, s).

        For Maxwellian velocities whose relative velocity has the variance :math:`T\\,\\mathtt{inv}` per
        component (``inv`` :math:`= 1/m_i + 1/m_j` at equal temperatures, :math:`\\gamma_i/m_i + \\gamma_j/m_j`
        at the partial ones):

        * d = 3: :math:`\\omega_{ij} = \\pi\\sigma_{ij}^2 n_j\\chi_{ij}\\langle g\\rangle`,
          :math:`\\langle g\\rangle = \\sqrt{8T\\,\\mathtt{inv}/\\pi}`;
        * d = 2: :math:`\\omega_{ij} = 2\\sigma_{ij} n_j\\chi_{ij}\\langle g\\rangle`,
          :math:`\\langle g\\rangle = \\sqrt{\\pi T\\,\\mathtt{inv}/2}` (Rayleigh),

        i.e. ``PR_RATE`` times the mean of :math:`\\Theta(g\\cdot\\hat\\sigma)|\\hat g\\cdot\\hat\\sigma|` over the
        directions (1/4 on the sphere, :math:`1/\\pi` on the circle) times :math:`\\langle g\\rangle`.
        """
        if self.dimension == 3:
            return self.pair[:, :, PR_RATE] / 4.0 * np.sqrt(8.0 * T * inv / np.pi)
        return self.pair[:, :, PR_RATE] / np.pi * np.sqrt(0.5 * np.pi * T * inv)

    def collision_frequency(self, T=None):
        """Equilibrium collision frequency per particle of each species [1/time], shape (s,).

        :math:`\\omega_i = \\sum_j \\omega_{ij}` (:meth:`pair_frequencies` at equal temperatures), d = 3:
        :math:`\\sum_j \\pi\\sigma_{ij}^2 n_j\\chi_{ij}\\langle g\\rangle_{ij}`,
        :math:`\\langle g\\rangle_{ij} = \\sqrt{8T(1/m_i+1/m_j)/\\pi}`.
        """
        T = self.T0 if T is None else T
        m = self.masses
        inv = 1.0 / m[:, None] + 1.0 / m[None, :]
        return np.sum(self.pair_frequencies(T, inv), axis=1)


def particle_counts(fractions, N):
    """Split ``N`` particles among species by largest remainders, :math:`N_i \\approx x_iN`."""
    x = np.asarray(fractions, dtype=float)
    raw = x * N
    base = np.floor(raw).astype(np.int64)
    rest = int(N - base.sum())
    if rest > 0:
        order = np.argsort(-(raw - base), kind="stable")
        base[order[:rest]] += 1
    return base


#: Smallest positive solid fraction the simulation accepts: below it the reference collision time
#: (the unit of time, :math:`1/\\nu \\propto 1/\\phi`) makes the fourth velocity moments (:math:`\\propto\\phi^{-4}`) overflow
#: a double near 1e-75.  phi = 0 is the dilute limit.
MIN_PHI = 1e-50


def build_system(mixture, particles: int) -> System:
    """The constants of ``mixture`` (``mixture.size == 1``) simulated with ``particles`` per replica.

    Raises
    ------
    ValueError
        If the mixture is not one parameter point, or a species gets fewer
        than 2 particles.
    """
    if getattr(mixture, "size", None) != 1:
        raise ValueError(
            "esmc simulates one parameter point at a time: mixture.size must be 1; "
            f"got a mixture of shape {getattr(mixture, 'shape', None)}"
        )
    if isinstance(particles, bool) or not isinstance(particles, (int, np.integer)):
        raise ValueError(f"particles must be an integer; got {particles!r}")
    particles = int(particles)
    s = mixture.s
    m_all = np.asarray(mixture.masses, dtype=float).reshape(s)
    d_all = np.asarray(mixture.diameters, dtype=float).reshape(s)
    x = np.asarray(mixture.fractions, dtype=float).reshape(s)
    phi = float(np.asarray(mixture.phi).reshape(()))
    if 0.0 < phi < MIN_PHI:
        raise ValueError(f"phi = {phi:g}: the simulation needs phi = 0 (the Boltzmann limit) or phi >= {MIN_PHI:g} "
                         "(its time unit, the collision time, would overflow)")
    dim = mixture_dimension(mixture)
    alpha = np.asarray(mixture.alpha_ij, dtype=float).reshape(s, s)
    chi = np.asarray(mixture.chi, dtype=float).reshape(s, s)
    a_ref, b_ref = mixture.reference

    counts = particle_counts(x, particles)
    if np.any(counts < 2):
        bad = int(np.argmin(counts))
        raise ValueError(
            f"particles: species {bad} (x = {x[bad]:g}) gets {int(counts[bad])} of {particles} particles; "
            "every species needs at least 2 (raise particles, or drop species with x = 0)"
        )
    if np.any(counts < FEW_PARTICLES):
        few = int(np.argmin(counts))
        warnings.warn(
            f"species {few} (x = {x[few]:g}) has only {int(counts[few])} particles per replica: its T_i/T and c_i "
            f"come with noise of order 1/sqrt(N_i) per step and its collisions with itself are rare; "
            f"use at least {FEW_PARTICLES} (particles >= {int(np.ceil(FEW_PARTICLES / x[few]))})",
            EsmcWarning,
            stacklevel=3,
        )
    xs = counts / particles
    rel = np.abs(xs - x) / x
    if np.any(rel > 2e-3):
        warnings.warn(
            f"with {particles} particles the simulated mole fractions {xs} differ from the mixture's {x} "
            f"by up to {rel.max():.2g} (relative); raise particles",
            EsmcWarning,
            stacklevel=3,
        )
    off = np.zeros(s + 1, dtype=np.int64)
    off[1:] = np.cumsum(counts)

    m = m_all / m_all[a_ref]
    sig_d = d_all / (0.5 * (d_all[a_ref] + d_all[b_ref]))
    sigma = 0.5 * (sig_d[:, None] + sig_d[None, :])
    dilute = phi == 0.0
    # number density in sigma_ab^-d: n = phi / (v_d sum_i x_i sigma_i^d), v_3 = pi/6, v_2 = pi/4; nominal at phi = 0
    n = (1.0 if dilute else phi) / (BALL_VOLUME[dim] * np.sum(xs * sig_d**dim))
    nj = n * xs
    mij = m[:, None] * m[None, :] / (m[:, None] + m[None, :])

    pair = np.zeros((s, s, NPAIR))
    pair[:, :, PR_ELL] = 0.0 if dilute else sigma
    # S_d sigma_ij^(d-1) n_j chi_ij: 4 pi sigma_ij^2 n_j chi_ij (spheres), 2 pi sigma_ij n_j chi_ij (disks)
    pair[:, :, PR_RATE] = SPHERE_AREA[dim] * sigma ** (dim - 1) * nj[None, :] * chi
    pair[:, :, PR_MUJI] = m[None, :] / (m[:, None] + m[None, :])
    pair[:, :, PR_MUIJ] = m[:, None] / (m[:, None] + m[None, :])
    pair[:, :, PR_OPA] = 1.0 + alpha
    pair[:, :, PR_MRED] = mij
    pair[:, :, PR_DISS] = (1.0 - alpha**2) * mij
    # initial bounds: BOUND_SIGMAS thermal standard deviations at T(0), read here at each call
    pair[:, :, PR_W0] = _collide.BOUND_SIGMAS * np.sqrt(1.0 / m[:, None] + 1.0 / m[None, :])

    # (61): nu = sqrt(pi) n sigma_ab^(d-1) v0, v0 = sqrt(2 T (1/m_a + 1/m_b)); sigma_ab = 1 here
    nu_coef = float(np.sqrt(np.pi) * n * np.sqrt(2.0 * (1.0 / m[a_ref] + 1.0 / m[b_ref])))
    T0 = 1.0 / nu_coef**2
    return System(
        s=s, counts=counts, off=off, masses=m, pair=pair, fractions=xs, requested_fractions=x,
        n=float(n), nu_coef=nu_coef, T0=float(T0), chi=chi, alpha=alpha, sigma=sigma, phi=phi,
        reference=(int(a_ref), int(b_ref)), dimension=dim,
    )


@dataclasses.dataclass
class State:
    """Everything that changes during a run (what a checkpoint stores).

    Attributes
    ----------
    U : ndarray (R, N, 3)
        Stored velocities; peculiar velocities are :math:`V = S(\\lambda,\\gamma)U`.
    st : ndarray (R, NST)
        Float scalars per replica (``ST_*`` of :mod:`esmc.layout`).
    ist : ndarray (R, NIST) int64
        Counters per replica (``IS_*``).
    carry : ndarray (R, s, s)
        Fractional candidate counts.
    wmax : ndarray (R, s, s)
        Bounds on :math:`g\\cdot\\hat\\sigma` in units of :math:`\\sqrt T`.
    sums : ndarray (R, s, NSUM)
        Moment sums.
    rng : ndarray (R, 4) uint64
        xoshiro256** states.
    series : ndarray (R, nbins, n_series(s))
        Time-series accumulators.
    """

    U: np.ndarray
    st: np.ndarray
    ist: np.ndarray
    carry: np.ndarray
    wmax: np.ndarray
    sums: np.ndarray
    rng: np.ndarray
    series: np.ndarray

    FIELDS = ("U", "st", "ist", "carry", "wmax", "sums", "rng", "series")

    def arrays(self) -> dict:
        return {f: getattr(self, f) for f in self.FIELDS}

    @property
    def steps(self) -> np.ndarray:
        """Steps done per replica."""
        return self.ist[:, IS_STEP]


@pjit
def _init_replicas(U, off, masses, T0, rng, seed, first_replica, sums, dim):
    """Seed each replica's stream and draw the initial Maxwellian (66) with zero momentum per species.

    ``dim = 2``: planar velocities (one normal pair per particle, :math:`U_z = 0`); ``dim = 3`` draws
    two pairs per particle and uses three of the numbers, as it always did."""
    R = U.shape[0]
    s = masses.shape[0]
    for r in prange(R):
        seed_state(rng[r], seed, first_replica + r)
        Ur = U[r]
        for i in range(s):
            sd = np.sqrt(T0 / masses[i])  # V_0i^2/2 = T(0)/m_i per component
            lo = off[i]
            hi = off[i + 1]
            for k in range(lo, hi):
                z1, z2 = normal_pair(rng[r])
                Ur[k, 0] = sd * z1
                Ur[k, 1] = sd * z2
                if dim == 2:
                    Ur[k, 2] = 0.0
                else:
                    z3, _z4 = normal_pair(rng[r])
                    Ur[k, 2] = sd * z3
            # (66): subtract the species' mean velocity N_i^-1 sum_k V_k(0)
            for c in range(3):
                mean = 0.0
                for k in range(lo, hi):
                    mean += Ur[k, c]
                mean /= hi - lo
                for k in range(lo, hi):
                    Ur[k, c] -= mean
        recompute_sums(Ur, off, sums[r])


def make_config(system: System, shear: float, h: float, thermostat: bool = True, measure: int = MEAS_ALL) -> np.ndarray:
    """The run constants (``CF_*``) of :mod:`esmc.layout`; ``measure`` the ``MEAS_*`` bit mask."""
    cfg = np.zeros(NCF)
    cfg[CF_A] = shear * system.nu_coef * np.sqrt(system.T0)  # = shear, since nu(T0) = 1
    cfg[CF_H] = h
    cfg[CF_NUC] = system.nu_coef
    cfg[CF_NTOT] = system.N
    # Rebase thresholds: |gamma| <= 0.5 keeps V_x = lambda (U_x - gamma U_y) well
    # conditioned; |ln lambda| <= 0.5; and at least once per 2 collisions per
    # particle, so the O(N) rebase costs a few percent of the collisions at most.
    cfg[CF_GREB] = 0.5
    cfg[CF_LREB] = 0.5
    cfg[CF_CREB] = 2.0
    cfg[CF_T0] = system.T0
    cfg[CF_THERMO] = 1.0 if thermostat else 0.0
    cfg[CF_MEAS] = float(int(measure))
    cfg[CF_DIM] = float(system.dimension)
    return cfg


def new_state(system: System, replicas: int, seed: int, nbins: int, first_replica: int = 0) -> State:
    """Initial state of ``replicas`` replicas: Maxwellian at :math:`T(0)`, :math:`S = I`, empty series."""
    R = int(replicas)
    N = system.N
    s = system.s
    U = np.zeros((R, N, 3))
    rng = np.zeros((R, 4), dtype=np.uint64)
    sums = np.zeros((R, s, NSUM))
    _init_replicas(U, system.off, system.masses, system.T0, rng, np.uint64(seed), first_replica, sums,
                   system.dimension)
    st = np.zeros((R, NST))
    st[:, ST_LAM] = 1.0
    ist = np.zeros((R, NIST), dtype=np.int64)
    carry = np.zeros((R, s, s))
    wmax = np.broadcast_to(system.pair[:, :, PR_W0], (R, s, s)).copy()
    series = np.zeros((R, nbins, n_series(s)))
    return State(U=U, st=st, ist=ist, carry=carry, wmax=wmax, sums=sums, rng=rng, series=series)
