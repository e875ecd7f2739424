"""The homogeneous state with Sonine coefficients a_{i,2}..a_{i,K} as a value (:class:`SonineState`).

Its own module, below the request (:mod:`granvisc.request` checks a ``state=`` argument against it)
and the Sonine-order solve (:mod:`granvisc._sonine_state` computes it), so neither imports the
other.  The state is that of (35) of Garzo & Montanero, PRE 67, 021204 (2003), with the moment
equations carried to a_{i,K}.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .mixture import Mixture

__all__ = ["SonineState"]


@dataclass
class SonineState:
    """Homogeneous state (35) with Sonine coefficients a_{i,2}..a_{i,K} (:func:`granvisc._sonine_state.homogeneous_state_sonine`).

    Attributes
    ----------
    gamma : (..., s) temperature ratios T_i/T; a : (..., s, K - 1) a_{i,2}..a_{i,K} (empty for K = 0);
    c : (..., s) c_i = 2 a_{i,2} of (43); zeta : (...) zeta* = zeta^(0)/nu; status : (...) int;
    K : the order; mixture : the mixture; linear : the convention (see ``_kstate_eval``).
    """

    gamma: np.ndarray
    a: np.ndarray
    c: np.ndarray
    zeta: np.ndarray
    status: np.ndarray
    K: int
    mixture: Mixture | None = field(default=None, repr=False)
    #: ``False``: the products-kept variant (``homogeneous_state_sonine(..., linear=False)``)
    linear: bool = True
