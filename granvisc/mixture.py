"""The mixture: species, composition, density, inelasticity; validated and broadcast.

A :class:`Mixture` holds *s* >= 1 species of smooth inelastic hard spheres with
masses :math:`m_i`, diameters :math:`\\sigma_i`, mole fractions :math:`x_i`, a
total solid fraction :math:`\\phi` and restitution coefficients
:math:`\\alpha_{ij}`.  Every parameter may be an array; they broadcast to a
common *batch shape* so that one call evaluates a whole grid.  Species are the
last axis (``(..., s)``), pairs the last two (``(..., s, s)``).

Units.  The results of :mod:`granvisc` are reported in the seed paper's reduced
units (eqs. (60)-(61)): :math:`\\eta^* = \\nu\\eta/(nT)` with
:math:`\\nu = \\sqrt\\pi\\, n\\sigma_{12}^2 v_0` and
:math:`v_0 = \\sqrt{2T(m_1+m_2)/(m_1m_2)}` (eq. (33)).  They depend on ratios
only, so masses and diameters may be given in any unit.  For one species the
same definition is used with species 2 = species 1 (so that a one-species gas
and a "mixture" of two identical species have the same reduced numbers, and the
dilute elastic first-Sonine value is :math:`\\eta^* = 5/8`).  For *s* >= 3 the
pair that sets the unit is ``reference`` (default: the first two species).

Hard disks (``dimension=2``).  :math:`\\phi = (\\pi/4)\\sum_i n_i\\sigma_i^2` is the area
fraction, the contact values are Jenkins-Mancini's (:func:`granvisc.contact.jenkins_mancini`)
and the unit frequency is :math:`\\nu = \\sqrt\\pi\\,n\\sigma_{12}v_0` (:math:`\\sigma^2\\to\\sigma^{d-1}`):
for one species it is the :math:`\\nu_0` of the d-dimensional literature (Brey, Dufty, Kim &
Santos, PRE 58, 4638 (1998)), and the dilute elastic first-Sonine value is :math:`\\eta^* = 1`.
"""

from __future__ import annotations

import numbers
import warnings

import numpy as np

from . import contact as _contact
from . import defaults as _defaults
from .dimensions import DIMENSIONS, FACTS, check_dimension, dimension_facts

__all__ = ["Mixture", "GranviscWarning", "PHI_MAX", "PHI_WARN", "DIMENSIONS", "PHI_LIMITS", "unit_ball_volume",
           "DIAMETER_MAX"]

#: Solid fraction at and above which the input is refused, and above which a warning is issued,
#: by dimension: (phi_max, phi_warn) of :mod:`granvisc.dimensions` (the reasons are given there).
PHI_LIMITS = {d: (f.phi_max, f.phi_warn) for d, f in FACTS.items()}
#: The 3-d limits (the seed paper's case), kept as names of their own.
PHI_MAX, PHI_WARN = PHI_LIMITS[3]


def unit_ball_volume(dimension: int) -> float:
    """Volume :math:`v_d = \\pi^{d/2}/[2^d\\Gamma(d/2+1)]` of a ball of unit diameter: :math:`\\pi/6` (d = 3), :math:`\\pi/4` (d = 2).

    (:attr:`granvisc.dimensions.DimensionFacts.ball_volume`; another ``dimension`` is a ``ValueError``.)
    """
    return dimension_facts(dimension).ball_volume


_check_dimension = check_dimension
#: Tolerance on the sum of the mole fractions.
FRACTION_SUM_TOL = 1e-9
#: Diameters (in any unit) and the size ratio lie in [1/DIAMETER_MAX, DIAMETER_MAX].  The theory forms d-th
#: powers of the diameters and products of them (n sigma^d, the beta sigma_i sigma_j/sigma_ij of the contact
#: values (51)), which leave the double range for extreme ones: measured (d = 3, phi = 0.2, first Sonine and
#: N = 2), every diameter in [1e-50, 1e50] gives finite results, 1e+-60 overflow (size_ratio=1e300 ended in
#: "contact model returned chi_ij outside (0, inf)").  1e25 keeps a factor 1e25 from that edge, and the widest
#: spread it allows (1e50) is inside the measured one.
DIAMETER_MAX = 1e25


def _is_index(v) -> bool:
    """An integer (numpy integers too), not a bool: a species index."""
    return isinstance(v, numbers.Integral) and not isinstance(v, (bool, np.bool_))


def _check_reference(reference, s: int) -> tuple:
    """``reference`` as a pair of species indices in [0, s - 1]; default (0, 1), (0, 0) for one species.

    Only integers: ``(0.7, 1.2)``, ``('0', '1')``, ``'01'``, ``(True, False)``, ``5`` are a ``ValueError``
    (``int()`` would truncate or parse them).
    """
    if reference is None:
        return (0, 1) if s > 1 else (0, 0)
    pair = None
    if not isinstance(reference, (str, bytes)) and np.ndim(reference) == 1:
        pair = tuple(reference)
    if pair is None or len(pair) != 2 or not all(_is_index(r) and 0 <= int(r) < s for r in pair):
        raise ValueError(f"reference must be two species indices (integers) in [0, {s - 1}]; got {_short(reference)}")
    return tuple(int(r) for r in pair)


class GranviscWarning(UserWarning):
    """Warnings about inputs that are accepted but outside the tested range."""


def _short(value, limit=80):
    text = repr(value)
    return text if len(text) <= limit else text[: limit - 3] + "..."


def _as_float_array(value, name):
    """``value`` as a new float array (a copy: later changes to the caller's array do not reach the mixture).

    Only real numbers: strings, bytes, bools, complex numbers, None and ragged nested
    lists are refused (numpy would turn "0.2" into 0.2 and True into 1.0).
    """
    if isinstance(value, (str, bytes, bool, np.bool_)) or value is None:
        raise ValueError(f"{name} must be a number or an array of numbers; got {_short(value)}")
    try:
        raw = np.asarray(value)
    except ValueError:  # ragged nesting
        raw = None
    if raw is None or raw.dtype == object and raw.ndim > 0 and any(
            isinstance(v, (list, tuple, np.ndarray)) for v in raw.reshape(-1)):
        raise ValueError(f"{name} is a ragged nested list; give an array of one shape (species on the last axis)")
    if raw.dtype.kind == "O":
        if not all(isinstance(v, numbers.Real) and not isinstance(v, (bool, np.bool_)) for v in raw.reshape(-1)):
            raise ValueError(f"{name} must be a number or an array of numbers; got {_short(value)}")
    elif raw.dtype.kind not in "iuf":
        raise ValueError(f"{name} must be a number or an array of numbers; got {_short(value)}"
                         + (" (a bool is not a number here)" if raw.dtype.kind == "b" else ""))
    try:
        a = np.array(raw, dtype=float, copy=True)
    except OverflowError:  # a Python integer beyond the float range (10**400)
        raise ValueError(f"{name} must be finite (no NaN or inf); got {_short(value)}, beyond the float range") from None
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{name} must be finite (no NaN or inf); got {_short(value)}")
    return a


def _species_array(value, name):
    """A per-species parameter: a number, a list/tuple or an array, species on the LAST axis.

    Lists and tuples mean exactly what ``numpy.asarray`` of them means: ``[[1, 2], [3, 4]]``
    is two points of two species each (point 0: species masses 1 and 2), the same as
    ``np.array([[1, 2], [3, 4]])``.
    """
    a = _as_float_array(value, name)
    if a.ndim == 0:
        a = a[None]
    if a.shape[-1] == 0:
        raise ValueError(f"{name} must name at least one species")
    return a


def _check_range(a, name, lo, hi, lo_open, hi_open, shown=None):
    bad = (a < lo) | (a > hi)
    if lo_open:
        bad |= a == lo
    if hi_open:
        bad |= a == hi
    if np.any(bad):
        first = np.asarray(a)[bad].flat[0]
        interval = f"{'(' if lo_open else '['}{lo:g}, {'inf' if hi == np.inf else f'{hi:g}'}{')' if hi_open else ']'}"
        raise ValueError(f"{shown or name} must lie in {interval}; got {float(first)!r}")


class Mixture:
    """A granular mixture of *s* species of smooth inelastic hard spheres.

    Give either the binary shorthand (``mass_ratio``, ``size_ratio``, ``x1``:
    species 1 and 2 with :math:`m_1/m_2`, :math:`\\sigma_1/\\sigma_2`,
    :math:`x_1`) or the per-species ``masses``, ``diameters``, ``fractions``.

    Parameters
    ----------
    phi : array_like
        Total solid fraction :math:`\\phi = \\sum_i (\\pi/6) n_i\\sigma_i^3` [-],
        in [0, 0.6); a :class:`GranviscWarning` above 0.5.  For disks (``dimension=2``)
        the area fraction :math:`\\phi = \\sum_i (\\pi/4) n_i\\sigma_i^2`, in [0, 0.8);
        a warning above 0.65.
    alpha : array_like, optional
        One coefficient of normal restitution for every pair, in (0, 1] [-].
    alpha_ij : array_like, shape (..., s, s), optional
        The full symmetric matrix :math:`\\alpha_{ij}` instead of ``alpha``.
    mass_ratio, size_ratio, x1 : array_like, optional
        Binary shorthand: :math:`m_1/m_2 > 0`, :math:`\\sigma_1/\\sigma_2` in [1e-25, 1e25]
        (:data:`granvisc.mixture.DIAMETER_MAX`),
        :math:`x_1 \\in [0, 1]` (defaults 1, 1, 1/2, ``granvisc.defaults.SHORTHAND``,
        when the other shorthand parameters are given).
    masses, diameters : sequence or array_like, shape (..., s), optional
        Masses [any mass unit], positive, and diameters [any length unit], in [1e-25, 1e25]
        (:data:`granvisc.mixture.DIAMETER_MAX`).
        A diameter list defaults to all ones, a mass list to all ones.
    fractions : sequence or array_like, shape (..., s), optional
        Mole fractions, each in [0, 1], summing to 1 (default: equal).

        The rule for all three: the **last axis is the species**, and a (nested)
        list or tuple means what ``numpy.asarray`` of it means, so
        ``masses=[[1, 2], [3, 4]]`` and ``masses=np.array([[1, 2], [3, 4]])`` are the
        same two points of two species (masses 1, 2 and 3, 4).  Ragged lists are refused.
    contact : str or callable, optional
        Pair correlation at contact: ``"carnahan-starling"`` (eq. (51), the
        default), ``"boltzmann"`` (:math:`\\chi=1`), or a callable
        ``(phi, fractions, diameters) -> chi`` (see :mod:`granvisc.contact`).
    dimension : {3, 2}, optional
        3 (hard spheres, the seed paper's case, default) or 2 (hard disks).  It sets
        the meaning of ``phi``, the default contact model, the collision geometry and
        the reduced units (:math:`\\nu = \\sqrt\\pi\\,n\\sigma_{12}^{d-1}v_0`).
    reference : tuple of two ints, optional
        The species pair (a, b) whose :math:`\\sigma_{ab}` and
        :math:`v_0=\\sqrt{2T(1/m_a+1/m_b)}` set the reduced units (60)-(61).
        Default (0, 1); (0, 0) for one species.

    Raises
    ------
    ValueError
        For any parameter outside its valid range; the message names it.

    Notes
    -----
    Every parameter must be a real number or an array of them: strings (``phi="0.2"``),
    bools, complex numbers and None are refused with a ``ValueError`` naming it.

    A Mixture is **immutable** (as ``fractions.Fraction``, ``datetime`` or a frozen
    dataclass): its arrays are read-only copies of the input and assigning an attribute
    raises ``AttributeError``, so derived numbers (the cached contact values) can never
    go stale.  :meth:`replace` returns a new, validated mixture with some parameters changed.
    """

    __slots__ = ("phi", "masses", "diameters", "fractions", "alpha_ij", "contact_model", "reference", "dimension", "_chi")

    def __init__(
        self,
        *,
        phi,
        alpha=None,
        alpha_ij=None,
        mass_ratio=None,
        size_ratio=None,
        x1=None,
        masses=None,
        diameters=None,
        fractions=None,
        contact=None,
        reference=None,
        dimension=3,
    ):
        dimension = _check_dimension(dimension)
        phi_max, phi_warn = PHI_LIMITS[dimension]
        shorthand = any(v is not None for v in (mass_ratio, size_ratio, x1))
        explicit = any(v is not None for v in (masses, diameters, fractions))
        if shorthand and explicit:
            raise ValueError(
                "give either the binary shorthand (mass_ratio, size_ratio, x1) "
                "or masses/diameters/fractions, not both"
            )
        if shorthand or not explicit:
            mr = _as_float_array(_defaults.MASS_RATIO if mass_ratio is None else mass_ratio, "mass_ratio")
            sr = _as_float_array(_defaults.SIZE_RATIO if size_ratio is None else size_ratio, "size_ratio")
            xx = _as_float_array(_defaults.X1 if x1 is None else x1, "x1")
            _check_range(mr, "mass_ratio", 0.0, np.inf, True, True)
            _check_range(sr, "size_ratio", 1.0 / DIAMETER_MAX, DIAMETER_MAX, False, False)
            _check_range(xx, "x1", 0.0, 1.0, False, False)
            m = np.stack(np.broadcast_arrays(mr, np.ones_like(mr)), axis=-1)
            d = np.stack(np.broadcast_arrays(sr, np.ones_like(sr)), axis=-1)
            x = np.stack(np.broadcast_arrays(xx, 1.0 - xx), axis=-1)
        else:
            first, value = next((n, v) for n, v in (("masses", masses), ("diameters", diameters),
                                                     ("fractions", fractions)) if v is not None)
            s = _species_array(value, first).shape[-1]
            m = np.ones(s) if masses is None else _species_array(masses, "masses")
            d = np.ones(s) if diameters is None else _species_array(diameters, "diameters")
            x = np.full(s, 1.0 / s) if fractions is None else _species_array(fractions, "fractions")
            counts = {"masses": m.shape[-1], "diameters": d.shape[-1], "fractions": x.shape[-1]}
            if len(set(counts.values())) != 1:
                raise ValueError(f"masses, diameters and fractions name different numbers of species: {counts}")
            _check_range(m, "masses", 0.0, np.inf, True, True)
            _check_range(d, "diameters", 1.0 / DIAMETER_MAX, DIAMETER_MAX, False, False)
            _check_range(x, "fractions", 0.0, 1.0, False, False)
            total = np.sum(x, axis=-1)
            if np.any(np.abs(total - 1.0) > FRACTION_SUM_TOL):
                worst = np.asarray(total).flat[np.argmax(np.abs(total - 1.0))]
                raise ValueError(f"fractions must sum to 1 (within {FRACTION_SUM_TOL:g}); they sum to {float(worst)!r}")
            x = x / total[..., None]
        s = m.shape[-1]

        phi_a = _as_float_array(phi, "phi")
        if np.any(phi_a < 0) or np.any(phi_a >= phi_max):
            bad = phi_a[(phi_a < 0) | (phi_a >= phi_max)].flat[0]
            what = "" if dimension == 3 else " (area fraction of disks)"
            raise ValueError(f"phi{what} must lie in [0, {phi_max:g}); got {float(bad)!r}")
        if np.any(phi_a > phi_warn):
            warnings.warn(
                f"phi > {phi_warn:g} is outside the fluid range in which Enskog theory has been "
                "tested against simulations; results there are extrapolations",
                GranviscWarning,
                stacklevel=2,
            )

        if (alpha is None) == (alpha_ij is None):
            raise ValueError("give exactly one of alpha (one value for every pair) or alpha_ij (the s x s matrix)")
        if alpha is not None:
            a = _as_float_array(alpha, "alpha")
            _check_range(a, "alpha", 0.0, 1.0, True, False)
            aij = np.broadcast_to(a[..., None, None], a.shape + (s, s))
        else:
            aij = _as_float_array(alpha_ij, "alpha_ij")
            if aij.ndim < 2 or aij.shape[-2:] != (s, s):
                raise ValueError(f"alpha_ij must have shape (..., {s}, {s}); got {aij.shape}")
            _check_range(aij, "alpha_ij", 0.0, 1.0, True, False)
            if not np.array_equal(aij, np.swapaxes(aij, -1, -2)):
                raise ValueError("alpha_ij must be symmetric (alpha_ij == alpha_ji)")

        try:
            batch = np.broadcast_shapes(phi_a.shape, m.shape[:-1], d.shape[:-1], x.shape[:-1], aij.shape[:-2])
        except ValueError:
            raise ValueError("the parameters do not broadcast to a common shape") from None

        reference = _check_reference(reference, s)

        model = _contact.resolve(contact, dimension)
        set_ = object.__setattr__
        # broadcast_to gives read-only views of arrays owned by this mixture (copies of the input)
        set_(self, "phi", np.broadcast_to(phi_a, batch))
        set_(self, "masses", np.broadcast_to(m, batch + (s,)))
        set_(self, "diameters", np.broadcast_to(d, batch + (s,)))
        set_(self, "fractions", np.broadcast_to(x, batch + (s,)))
        set_(self, "alpha_ij", np.broadcast_to(aij, batch + (s, s)))
        set_(self, "contact_model", model)
        set_(self, "reference", reference)
        set_(self, "dimension", dimension)
        set_(self, "_chi", None)

    # ---------------------------------------------------------- immutability
    def __setattr__(self, name, value):
        raise AttributeError(
            f"a Mixture is immutable (cached contact values would go stale); use "
            f"mixture.replace({name}=...) for a new, validated mixture")

    def __delattr__(self, name):
        raise AttributeError("a Mixture is immutable")

    def __getstate__(self):
        return {k: getattr(self, k) for k in self.__slots__ if k != "_chi"}

    def __setstate__(self, state):
        for k, v in state.items():
            object.__setattr__(self, k, v)
        object.__setattr__(self, "_chi", None)

    def replace(self, **changes) -> "Mixture":
        """A new mixture with ``changes`` applied (validated like the constructor).

        Keywords: ``phi``, ``alpha`` or ``alpha_ij``, ``masses``, ``diameters``,
        ``fractions``, ``contact``, ``reference``, ``dimension``.
        """
        allowed = {"phi", "alpha", "alpha_ij", "masses", "diameters", "fractions", "contact", "reference", "dimension"}
        bad = set(changes) - allowed
        if bad:
            raise ValueError(f"replace() takes {', '.join(sorted(allowed))}; got {', '.join(sorted(bad))}")
        kw = dict(phi=self.phi, masses=self.masses, diameters=self.diameters, fractions=self.fractions,
                  alpha_ij=self.alpha_ij, contact=self.contact_model, reference=self.reference,
                  dimension=self.dimension)
        if "dimension" in changes and "contact" not in changes:
            names = [n for n, m in _contact.MODELS.items() if m is self.contact_model]
            if names and changes["dimension"] not in _contact.MODEL_DIMENSIONS[names[0]]:
                kw["contact"] = None  # a named model written for the old dimension only: the new one's default
        if "alpha" in changes:
            kw.pop("alpha_ij")
        kw.update(changes)
        return Mixture(**kw)

    # ------------------------------------------------------------------ shape
    @property
    def s(self) -> int:
        """Number of species."""
        return self.masses.shape[-1]

    @property
    def shape(self) -> tuple:
        """Batch shape of the parameter grid."""
        return self.phi.shape

    @property
    def size(self) -> int:
        """Number of parameter points."""
        return int(np.prod(self.shape, dtype=np.int64))

    # ------------------------------------------------------- derived numbers
    @property
    def number_density(self) -> np.ndarray:
        """Total number density :math:`n = \\phi/[v_d\\sum_i x_i\\sigma_i^d]` [1/length^d], shape (...); :math:`v_3 = \\pi/6`, :math:`v_2 = \\pi/4`."""
        d = self.dimension
        return self.phi / (unit_ball_volume(d) * np.sum(self.fractions * self.diameters**d, axis=-1))

    @property
    def partial_densities(self) -> np.ndarray:
        """:math:`n_i = x_i n` [1/length^3], shape (..., s)."""
        return self.fractions * self.number_density[..., None]

    @property
    def sigma_ij(self) -> np.ndarray:
        """:math:`\\sigma_{ij} = (\\sigma_i+\\sigma_j)/2` [length], shape (..., s, s)."""
        d = self.diameters
        return 0.5 * (d[..., :, None] + d[..., None, :])

    @property
    def mu_ij(self) -> np.ndarray:
        """:math:`\\mu_{ij} = m_i/(m_i+m_j)` [-], shape (..., s, s)."""
        m = self.masses
        return m[..., :, None] / (m[..., :, None] + m[..., None, :])

    @property
    def chi(self) -> np.ndarray:
        """Pair correlation at contact :math:`\\chi_{ij}` [-], shape (..., s, s) (cached)."""
        if self._chi is None:
            object.__setattr__(
                self, "_chi", _contact.evaluate(self.contact_model, self.phi, self.fractions, self.diameters)
            )
        return self._chi

    def v0(self, T=1.0) -> np.ndarray:
        """Thermal speed of the reduced units, :math:`\\sqrt{2T(1/m_a+1/m_b)}` (eq. (33)), shape (...)."""
        a, b = self.reference
        return np.sqrt(2.0 * T * (1.0 / self.masses[..., a] + 1.0 / self.masses[..., b]))

    def nu(self, T=1.0) -> np.ndarray:
        """Effective collision frequency :math:`\\nu = \\sqrt\\pi\\, n\\sigma_{ab}^{d-1} v_0` (eq. (61); d = 3: :math:`\\sigma_{ab}^2`), shape (...)."""
        a, b = self.reference
        return np.sqrt(np.pi) * self.number_density * self.sigma_ij[..., a, b] ** (self.dimension - 1) * self.v0(T)

    # ------------------------------------------------------------- utilities
    def __getitem__(self, index) -> "Mixture":
        """The sub-grid ``mixture[index]`` (index over the batch axes)."""
        if not isinstance(index, tuple):
            index = (index,)
        idx_s = index + (Ellipsis, slice(None)) if Ellipsis not in index else index + (slice(None),)
        idx_p = index + (Ellipsis, slice(None), slice(None)) if Ellipsis not in index else index + (slice(None), slice(None))
        phi = self.phi[index]
        return Mixture(
            phi=phi,
            masses=self.masses[idx_s],
            diameters=self.diameters[idx_s],
            fractions=self.fractions[idx_s],
            alpha_ij=self.alpha_ij[idx_p],
            contact=self.contact_model,
            reference=self.reference,
            dimension=self.dimension,
        )

    def permuted(self, order) -> "Mixture":
        """The same mixture with its species reordered (``order`` a permutation of range(s)).

        The reference pair follows the species, so every reduced output is
        permuted in the same way and nothing else changes.
        """
        given = order
        order = list(order) if not isinstance(order, (str, bytes)) and np.ndim(order) == 1 else None
        if (order is None or not all(_is_index(k) for k in order)
                or sorted(int(k) for k in order) != list(range(self.s))):
            raise ValueError(f"order must be a permutation of range({self.s}) (integers); got {_short(given)}")
        order = [int(k) for k in order]
        inv = {old: new for new, old in enumerate(order)}
        return Mixture(
            phi=self.phi,
            masses=self.masses[..., order],
            diameters=self.diameters[..., order],
            fractions=self.fractions[..., order],
            alpha_ij=self.alpha_ij[..., order, :][..., :, order],
            contact=self.contact_model,
            reference=(inv[self.reference[0]], inv[self.reference[1]]),
            dimension=self.dimension,
        )

    def __repr__(self) -> str:
        dim = "" if self.dimension == 3 else f", dimension={self.dimension}"
        if self.size == 1:
            f = lambda a: np.array2string(np.asarray(a).reshape(-1), precision=6, separator=", ")  # noqa: E731
            return (
                f"Mixture(s={self.s}, masses={f(self.masses)}, diameters={f(self.diameters)}, "
                f"fractions={f(self.fractions)}, phi={float(self.phi.reshape(-1)[0]):g}, "
                f"alpha_ij={f(self.alpha_ij)}{dim})"
            )
        return f"Mixture(s={self.s}, shape={self.shape}{dim})"
