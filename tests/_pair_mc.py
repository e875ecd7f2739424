"""Monte Carlo of the pair collision integrals in d = 2 or 3 dimensions (shared by test_monte_carlo, test_derivations_in_d_dimensions).

Samples the two Maxwellians of a pair (widths b_i, b_j: <V_a^2> = 1/(2b) per component), the
direction sigma-hat uniform on the unit sphere (d = 3) or circle (d = 2), and applies the collision
rule (3) literally; every integral is then the solid angle times a sample mean, with its standard
error.  The first-Sonine factors are those of (43) in d dimensions.
"""

from __future__ import annotations

import numpy as np

#: samples per integral, in chunks; the standard errors are then 0.1-3 % of each integral (asserted in check)
N_SAMPLES = 4_000_000
CHUNK = 500_000


def sonine_weight(b, V, d=3):
    """Coefficient of c in the first-Sonine factor (43): (b^2V^4 - (d+2)bV^2 + d(d+2)/4)/4."""
    v2 = np.sum(V * V, axis=1)
    return 0.25 * (b * b * v2 * v2 - (d + 2) * b * v2 + d * (d + 2) / 4)


def grad_weights(b, V, S, d=3):
    """d/dV_x of the first-Sonine Phi over Phi: value and c-coefficient (43)."""
    return -2 * b * V[:, 0], -2 * b * V[:, 0] * S + 0.25 * (4 * b * b * np.sum(V * V, 1) - 2 * (d + 2) * b) * V[:, 0]


def _directions(rng, d):
    if d == 3:
        s = rng.normal(size=(CHUNK, 3))
        return s / np.linalg.norm(s, axis=1, keepdims=True)
    th = rng.uniform(0, 2 * np.pi, size=CHUNK)
    return np.stack([np.cos(th), np.sin(th)], 1)


def monte_carlo(integrands, b_i, b_j, mu_ji, alpha, seed, d=3):
    """(Omega_d <f>, its standard error) for each per-sample integrand f(sample); Omega = 4 pi, 2 pi.

    ``integrands(smp)`` returns a list of arrays; ``smp`` holds V1, V2 (Maxwellian samples),
    s (uniform unit vectors), sg = s.g, rate = Theta(sg) sg, V1p (post-collision V1 by (3)),
    S1, S2 (Sonine weights).
    """
    rng = np.random.default_rng(seed)
    tot = tot2 = None
    n = 0
    while n < N_SAMPLES:
        V1 = rng.normal(scale=np.sqrt(0.5 / b_i), size=(CHUNK, d))
        V2 = rng.normal(scale=np.sqrt(0.5 / b_j), size=(CHUNK, d))
        s = _directions(rng, d)
        sg = np.sum(s * (V1 - V2), axis=1)
        smp = {
            "V1": V1, "V2": V2, "s": s, "sg": sg, "rate": np.where(sg > 0, sg, 0.0),
            "V1p": V1 - (mu_ji * (1 + alpha) * sg)[:, None] * s,
            "S1": sonine_weight(b_i, V1, d), "S2": sonine_weight(b_j, V2, d),
        }
        vals = np.array([np.broadcast_to(f, (CHUNK,)) for f in integrands(smp)])
        tot = vals.sum(1) if tot is None else tot + vals.sum(1)
        tot2 = (vals**2).sum(1) if tot2 is None else tot2 + (vals**2).sum(1)
        n += CHUNK
    mean = tot / n
    se = np.sqrt(np.maximum(tot2 / n - mean**2, 0) / (n - 1))
    omega = 4 * np.pi if d == 3 else 2 * np.pi
    return omega * mean, omega * se


def check(name, generated, factor, mc, scale):
    """generated[k] == factor * mc[k] within 5 standard errors (a false alarm once in ~10^6 checks).

    The Monte Carlo must resolve 3 % of ``scale`` for the c = 0 term (k = 0) and 30 % of the larger
    of the coefficient and a fifth of ``scale`` for the cumulant coefficients (their Sonine weights
    have heavy tails; the exact check of those coefficients is
    test_cumulant_terms_are_the_sonine_operator), so a wrong form cannot pass.
    """
    mean, se = mc
    for k, g in enumerate(generated):
        est, err = factor * mean[k], abs(factor) * se[k]
        floor = 0.03 * scale if k == 0 else 0.3 * max(abs(g), 0.2 * scale)
        assert err < floor, f"{name}[{k}]: Monte Carlo too noisy to test ({err} vs {floor})"
        assert abs(g - est) < 5 * err + 1e-12 * scale, f"{name}[{k}]: generated {g} vs Monte Carlo {est} +- {err}"


def dxy(smp):
    """Theta(sg) sg (V1'_x V1'_y - V1_x V1_y): the shear moment's change per collision (C4)."""
    V1, V1p = smp["V1"], smp["V1p"]
    return smp["rate"] * (V1p[:, 0] * V1p[:, 1] - V1[:, 0] * V1[:, 1])
