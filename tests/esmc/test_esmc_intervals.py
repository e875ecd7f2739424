"""eta_ci95 and eta_stderr: the interval arithmetic by hand, the JSON, and (slow) coverage over many seeds.

The coverage test compares with the exact dilute elastic viscosity eta* = 5/8 x 1.016034
(Chapman & Cowling), not with anything this code computes.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from scipy import stats

import esmc
import granvisc
from esmc.estimate import eta_estimate, resolve_estimator

pytestmark = [pytest.mark.esmc]

ETA_DILUTE = 5.0 / 8.0 * 1.016034


def test_plateau_interval_is_student_t_with_r_minus_1_dof():
    v = np.array([1.0, 1.2, 0.9, 1.1])
    e = eta_estimate(v, np.full(4, 0.01), np.full(4, 0.1), "plateau")
    se = np.std(v, ddof=1) / 2.0
    q = stats.t.ppf(0.975, 3)  # 3.18: 4 replicas, not the 1.96 of a normal
    assert e["eta"] == pytest.approx(1.05, abs=1e-15) and e["stderr"] == pytest.approx(se, rel=1e-12)
    assert e["dof"] == 3 and e["ci"] == pytest.approx([1.05 - q * se, 1.05 + q * se], rel=1e-12)
    assert e["bias"] == 0.0 and math.isnan(e["slope"])


def test_two_rate_extrapolation_interval_is_welch_satterthwaite_by_hand():
    y1, y2 = np.array([1.00, 1.02, 0.98]), np.array([0.95, 0.96, 0.94, 0.97])
    x1, x2 = 0.01, 0.03
    v = np.concatenate([y1, y2])
    a2 = np.concatenate([np.full(3, x1), np.full(4, x2)])
    g = np.concatenate([np.full(3, 0.1), np.full(4, 0.2)])
    e = eta_estimate(v, a2, g, "extrapolate")
    # the line through (x1, mean1) and (x2, mean2), evaluated at 0
    c1, c2 = x2 / (x2 - x1), -x1 / (x2 - x1)
    eta0 = c1 * y1.mean() + c2 * y2.mean()
    s1, s2 = y1.std(ddof=1) / math.sqrt(3), y2.std(ddof=1) / math.sqrt(4)
    t1, t2 = (c1 * s1) ** 2, (c2 * s2) ** 2
    se = math.sqrt(t1 + t2)
    dof = (t1 + t2) ** 2 / (t1**2 / 2 + t2**2 / 3)  # Welch-Satterthwaite
    q = stats.t.ppf(0.975, dof)
    assert e["eta"] == pytest.approx(eta0, rel=1e-12) and e["stderr"] == pytest.approx(se, rel=1e-10)
    assert e["dof"] == pytest.approx(dof, rel=1e-10)
    assert e["ci"] == pytest.approx([eta0 - q * se, eta0 + q * se], rel=1e-10)
    assert e["slope"] == pytest.approx((y2.mean() - y1.mean()) / (x2 - x1), rel=1e-10)
    assert e["bias"] == pytest.approx(v.mean() - eta0, rel=1e-10)


def test_auto_estimator_extrapolates_only_with_two_rates_and_a_spread():
    assert resolve_estimator("auto", 2, 8) == "extrapolate"
    assert resolve_estimator("auto", 1, 8) == "plateau"
    assert resolve_estimator("auto", 2, 2) == "plateau"  # one replica per rate: no spread to extrapolate with
    assert resolve_estimator("plateau", 2, 8) == "plateau"


def test_result_and_json_carry_the_interval():
    mix = granvisc.Mixture(masses=[1.0], phi=0.0, alpha=1.0)
    r = esmc.simulate(mix, particles=500, replicas=4, duration=30.0, theory=False)
    assert r.estimator == "extrapolate"
    lo, hi = r.eta_ci95
    assert lo < r.eta < hi
    assert (hi - lo) / 2 == pytest.approx(stats.t.ppf(0.975, r.eta_dof) * r.eta_stderr, rel=1e-12)
    d = json.loads(json.dumps(r.to_dict()))
    assert d["eta_ci95"] == pytest.approx([lo, hi]) and d["eta_bias"] == pytest.approx(r.eta_bias)


@pytest.mark.slow
def test_coverage_of_eta_ci95_at_the_exact_dilute_point():
    """40 independent small default-estimator runs: the 95 % intervals contain the exact value.

    Tolerances: with 40 runs and true coverage 95 %, the count inside is binomial(40, 0.95):
    P(<= 33 inside) = 1.4 %, so >= 34 (85 %) fails a correct interval rarely; the mean error
    over its standard error is ~N(0, 1) if unbiased: |z| <= 3 (0.3 % false alarms).
    """
    mix = granvisc.Mixture(masses=[1.0], phi=0.0, alpha=1.0)
    eta, inside = [], 0
    for seed in range(40):
        r = esmc.simulate(mix, particles=2000, replicas=8, duration=40.0, seed=5000 + seed, theory=False)
        eta.append(r.eta)
        inside += r.eta_ci95[0] <= ETA_DILUTE <= r.eta_ci95[1]
    eta = np.array(eta)
    z = (eta.mean() - ETA_DILUTE) / (eta.std(ddof=1) / math.sqrt(eta.size))
    assert inside >= 34, inside
    assert abs(z) <= 3.0, z
