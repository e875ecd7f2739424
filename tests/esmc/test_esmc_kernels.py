"""esmc kernels: random streams, moment bookkeeping, conservation laws, collision rate, reproducibility.

Every expected value here is computed independently of the code under test:
a pure-Python xoshiro256**, direct numpy sums over the particles, the
conservation laws, and the equilibrium collision frequency from the
mixture's own attributes.
"""

from __future__ import annotations

import numpy as np
import pytest

import granvisc
from esmc import rng as R
from esmc import measure as M
from esmc.advance import advance
from esmc.layout import IS_NCOLL, NSUM, ST_GAM, ST_LAM
from esmc.api import plan, simulate
from esmc.state import make_config, new_state

pytestmark = [pytest.mark.esmc, pytest.mark.numba]

MASK = (1 << 64) - 1


def _xoshiro_py(state, n):
    """Reference xoshiro256** in Python integers (Blackman & Vigna)."""
    s = list(state)
    out = []
    rotl = lambda x, k: ((x << k) | (x >> (64 - k))) & MASK  # noqa: E731
    for _ in range(n):
        out.append((rotl((s[1] * 5) & MASK, 7) * 9) & MASK)
        t = (s[1] << 17) & MASK
        s[2] ^= s[0]
        s[3] ^= s[1]
        s[1] ^= s[2]
        s[0] ^= s[3]
        s[2] ^= t
        s[3] = rotl(s[3], 45)
    return out, s


def test_xoshiro_matches_reference_implementation():
    st = np.zeros(4, dtype=np.uint64)
    R.seed_state(st, 12345, 3)
    start = [int(x) for x in st]
    want, final = _xoshiro_py(start, 50)
    got = []
    for _ in range(50):
        x, a, b, c, d = R.xo_next(st[0], st[1], st[2], st[3])
        st[:] = (a, b, c, d)
        got.append(int(x))
    assert got == want
    assert [int(x) for x in st] == final


def test_streams_differ_between_replicas_and_seeds():
    states = []
    for seed, rep in [(1, 0), (1, 1), (2, 0)]:
        st = np.zeros(4, dtype=np.uint64)
        R.seed_state(st, seed, rep)
        states.append(tuple(int(x) for x in st))
    assert len(set(states)) == 3


def test_uniforms_are_uniform():
    st = np.zeros(4, dtype=np.uint64)
    R.seed_state(st, 7, 0)
    u = np.array([R.uniform(st) for _ in range(200_000)])
    assert u.min() >= 0.0 and u.max() < 1.0
    # 20-bin chi-square, 19 dof: P(chi2 > 43.8) = 0.001
    counts, _ = np.histogram(u, bins=20, range=(0, 1))
    expected = u.size / 20
    assert np.sum((counts - expected) ** 2 / expected) < 43.8


def _setup(mix, N=2000, replicas=2, shear=0.1, duration=20.0):
    system, params, shears, layout = plan(
        mix, particles=N, replicas=replicas, seed=3, shear=shear, duration=duration, burn_in=1.0, h=3e-3,
        estimator="plateau", thermostat=True,
    )
    cfg = np.stack([make_config(system, float(a), params["h"]) for a in shears])
    state = new_state(system, replicas, 3, layout["nbins"])
    return system, cfg, state, layout


def _run(system, cfg, state, layout, nsteps):
    advance(state.U, system.off, system.masses, system.pair, cfg, state.st, state.ist, state.carry, state.wmax,
            state.sums, state.rng, state.series, layout["bin_steps"], nsteps, layout["total_steps"])


def _peculiar(state, r):
    U = state.U[r]
    lam, gam = state.st[r, ST_LAM], state.st[r, ST_GAM]
    return lam * np.stack([U[:, 0] - gam * U[:, 1], U[:, 1], U[:, 2]], axis=1)


def test_moment_contractions_match_direct_sums():
    """(69): the species' second moments sum V_a V_b (and sum V^2, V^4) from the kept sums equal direct
    sums over the particles."""
    rng = np.random.default_rng(0)
    U = rng.normal(size=(500, 3)) * [1.0, 2.0, 0.5]
    off = np.array([0, 200, 500])
    sums = np.zeros((2, NSUM))
    M.recompute_sums(U, off, sums)
    lam, gam = 1.3, -0.7
    V = lam * np.stack([U[:, 0] - gam * U[:, 1], U[:, 1], U[:, 2]], axis=1)
    out = np.zeros(6)
    for i in range(2):
        Vi = V[off[i]:off[i + 1]]
        M.species_second(sums[i], lam, gam, out)
        want = [np.sum(Vi[:, a] * Vi[:, b]) for a, b in [(0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)]]
        np.testing.assert_allclose(out, want, rtol=1e-12)
        v2 = np.sum(Vi**2, axis=1)
        np.testing.assert_allclose(M.species_v2(sums[i], lam, gam), v2.sum(), rtol=1e-12)
        np.testing.assert_allclose(M.species_v4(sums[i], lam, gam), np.sum(v2**2), rtol=1e-12)


def test_incremental_sums_track_the_particles_and_momentum_is_conserved():
    mix = granvisc.Mixture(mass_ratio=3.0, size_ratio=1.5, x1=0.3, phi=0.3, alpha=0.7)
    system, cfg, state, layout = _setup(mix)
    _run(system, cfg, state, layout, 3000)
    assert state.ist[:, IS_NCOLL].min() > 5000
    for r in range(state.U.shape[0]):
        fresh = np.zeros_like(state.sums[r])
        M.recompute_sums(state.U[r], system.off, fresh)
        # incremental updates since the last rebase: round-off only
        np.testing.assert_allclose(state.sums[r, :, :11], fresh[:, :11], rtol=1e-9)
        V = _peculiar(state, r)
        m = np.repeat(system.masses, system.counts)
        p = (m[:, None] * V).sum(axis=0)
        scale = np.sqrt(np.sum(m[:, None] * V**2))  # momentum scale sqrt(N m T) * sqrt(N)
        assert np.all(np.abs(p) < 1e-10 * scale)


def test_elastic_unsheared_collisions_conserve_energy_exactly():
    """(67)-(68): elastic collisions without shear conserve the kinetic energy exactly."""
    mix = granvisc.Mixture(mass_ratio=4.0, phi=0.25, alpha=1.0)
    system, cfg, state, layout = _setup(mix, shear=0.0)
    m = np.repeat(system.masses, system.counts)
    e0 = [np.sum(m[:, None] * _peculiar(state, r) ** 2) for r in range(2)]
    _run(system, cfg, state, layout, 3000)
    assert state.ist[:, IS_NCOLL].min() > 5000
    for r in range(2):
        e1 = np.sum(m[:, None] * _peculiar(state, r) ** 2)
        np.testing.assert_allclose(e1, e0[r], rtol=1e-11)


def test_thermostat_holds_the_temperature_of_an_unsheared_granular_gas():
    mix = granvisc.Mixture(mass_ratio=2.0, phi=0.2, alpha=0.6)
    system, cfg, state, layout = _setup(mix, shear=0.0)
    m = np.repeat(system.masses, system.counts)
    e0 = [np.sum(m[:, None] * _peculiar(state, r) ** 2) for r in range(2)]
    _run(system, cfg, state, layout, 3000)
    for r in range(2):
        e1 = np.sum(m[:, None] * _peculiar(state, r) ** 2)
        # without the thermostat T would fall by exp(-zeta* s) ~ exp(-0.4 * 9) here
        np.testing.assert_allclose(e1, e0[r], rtol=1e-10)


def test_shearing_work_heats_at_the_rate_of_eq_63():
    """dT/dt = -(2/3n) a P_xy (63): ln T(s) grows by -(2/3) int a* P*_xy ds."""
    mix = granvisc.Mixture(mass_ratio=2.0, phi=0.2, alpha=0.8)
    res = simulate(mix, particles=2000, replicas=2, seed=5, shear=0.3, duration=20.0, burn_in=1.0, theory=False)
    ts = res.series
    ds = np.diff(ts["s"])[0]
    grown = ts["ln_T"] - ts["ln_T"][:, :1]
    for key, rtol in (("pxy_collisional_accepted", 0.005), ("pxy_collisional", 0.05)):
        pxy = ts["pxy_kinetic"] + ts[key]
        predicted = -(2.0 / 3.0) * np.cumsum(ts["a_star"] * pxy, axis=1) * ds
        # both from the same bins; the bin-average discretisation of d ln T/ds is
        # second order in the bin width, and the heating is ~0.03 per unit s.  The
        # literal sum (70) is the momentum the accepted collisions moved, so the
        # balance holds to that discretisation (~1e-3 seen); the Rao-Blackwellised P^c
        # differs from it by its own noise, ~1 % for 2 replicas of 2000 particles here.
        np.testing.assert_allclose(grown[:, -1], predicted[:, -1] - predicted[:, :1].ravel(), rtol=rtol, err_msg=key)


def _collision_frequency_theory(mix):
    """sum_i x_i omega_i / nu: collisions suffered per particle per 1/nu, Maxwellian equilibrium."""
    x = mix.fractions.reshape(-1)
    n = float(mix.number_density)
    m = mix.masses.reshape(-1)
    sig = mix.sigma_ij.reshape(len(x), len(x))
    chi = mix.chi.reshape(len(x), len(x))
    T = 1.0
    gbar = np.sqrt(8.0 * T * (1.0 / m[:, None] + 1.0 / m[None, :]) / np.pi)
    omega = np.sum(np.pi * sig**2 * (n * x)[None, :] * chi * gbar, axis=1)
    return float(np.sum(x * omega) / float(mix.nu(T)))


@pytest.mark.parametrize(
    "kw",
    [
        dict(masses=[1.0], phi=0.3),
        dict(mass_ratio=8.0, size_ratio=2.0, x1=0.25, phi=0.2),
        dict(masses=[1.0, 2.0, 5.0], diameters=[1.0, 1.3, 0.7], fractions=[0.5, 0.3, 0.2], phi=0.15),
    ],
)
def test_equilibrium_collision_rate_counts_unlike_pairs_once(kw):
    """The ordered (i, j) loop with 1/2 N_i omega_max dt candidates gives the Enskog rate.

    A double counting of unlike pairs would change the total by tens of percent
    for these mixtures; the statistical error is the Poisson error of ~4e5
    collisions, 0.2 %, so 1 % is ~5 standard errors.
    """
    mix = granvisc.Mixture(alpha=1.0, **kw)
    res = simulate(mix, particles=4000, replicas=2, seed=11, shear=0.0, duration=25.0, burn_in=0.5, theory=False)
    measured = res.collisions_per_particle / res.params["duration"]
    np.testing.assert_allclose(measured, _collision_frequency_theory(mix), rtol=0.01)


def test_same_seed_same_run_for_any_number_of_threads():
    import numba

    if numba.config.NUMBA_NUM_THREADS < 2:
        pytest.skip("needs 2 numba threads")
    mix = granvisc.Mixture(mass_ratio=4.0, phi=0.2, alpha=0.8)
    kw = dict(particles=1000, replicas=3, seed=42, shear=0.1, duration=8.0, burn_in=1.0, theory=False)
    a = simulate(mix, threads=1, **kw)
    b = simulate(mix, threads=2, **kw)
    c = simulate(mix, **{**kw, "seed": 43})
    for key in ("eta", "pxy_kinetic", "ln_T", "c"):
        va = a.series[key] if key in a.series else getattr(a, key)
        vb = b.series[key] if key in b.series else getattr(b, key)
        assert np.array_equal(np.asarray(va), np.asarray(vb), equal_nan=True)
    assert a.collisions == b.collisions and a.candidates == b.candidates
    assert a.eta != c.eta


def test_thermostat_does_not_amplify_the_centre_of_mass_velocity():
    """Collisions conserve the total momentum and the thermostat scales every velocity by
    exp(zeta t/2), so round-off in the total momentum would grow as exp(zeta* s/2):
    by exp(80) here, enough to turn 1e-16 into O(1) and collapse P_yy and P_zz.
    The rebase removes the centre-of-mass velocity; P_yy* must stay near 1 and the
    total momentum at round-off."""
    mix = granvisc.Mixture(masses=[1.0], phi=0.4, alpha=0.6)  # zeta* = 1.6
    system, cfg, state, layout = _setup(mix, N=500, replicas=1, shear=0.1, duration=100.0)
    _run(system, cfg, state, layout, layout["total_steps"])
    V = _peculiar(state, 0)
    m = np.repeat(system.masses, system.counts)
    p = np.abs((m[:, None] * V).sum(axis=0))
    assert np.all(p < 1e-9 * np.sqrt(np.sum(m[:, None] * V**2)))
    pyy = np.sum(m * V[:, 1] ** 2) / np.sum(m[:, None] * V**2) * 3.0
    # 500 particles: P_yy*/p^k fluctuates by ~sqrt(2/500) = 6 %; a collapse gives < 0.3
    assert 0.7 < pyy < 1.3
