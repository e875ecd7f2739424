"""The facts of each dimension the library knows, in one table: hard disks (d = 2) and spheres (d = 3).

Every module that depends on the dimension reads it here (the mixture's checks and
limits, the default contact model, the kernels' geometry, the generated modules of
each dimension, the simulation's rates, the units printed): :func:`dimension_facts`
of the mixture's ``dimension``.  Standard library only, importing nothing of
granvisc, so that any layer may read it.

Geometry (the seed paper, Garzo & Montanero, PRE 67, 021204 (2003), is the d = 3 case):

* :math:`S_d = 2\\pi^{d/2}/\\Gamma(d/2)`, the area of the unit sphere (the full solid angle):
  :math:`4\\pi` (d = 3), :math:`2\\pi` (d = 2);
* :math:`v_d = \\pi^{d/2}/[2^d\\Gamma(d/2+1)]`, the volume of a ball of unit *diameter*:
  :math:`\\pi/6` (d = 3), :math:`\\pi/4` (d = 2), so that the solid fraction is
  :math:`\\phi = v_d\\, n\\sum_i x_i\\sigma_i^d` (below eq. (51)).

Units (eqs. (60)-(61), :math:`\\sigma^2\\to\\sigma^{d-1}` for d = 2): the unit frequency is
:math:`\\nu = \\sqrt\\pi\\, n\\sigma_{12}^{d-1}v_0`, :math:`v_0 = \\sqrt{2T(m_1+m_2)/(m_1m_2)}` (eq. (33)).
"""

from __future__ import annotations

import dataclasses
import math
import numbers

__all__ = ["DimensionFacts", "dimension_facts", "check_dimension", "DIMENSIONS", "GENERATED_STEMS", "FACTS"]

#: The stems of the generated modules (``granvisc/_generated/<stem><suffix>[_mp].py``): the
#: first-Sonine kernel's (``pairs``, ``fast``, ``monodisperse``) and the Sonine-order ones.
GENERATED_STEMS = ("pairs", "fast", "monodisperse", "sonine", "sonine_enskog")
#: Package of the generated modules.
GENERATED_PACKAGE = "granvisc._generated"


@dataclasses.dataclass(frozen=True)
class DimensionFacts:
    """What the library knows of one dimension ``dimension``.

    Attributes
    ----------
    dimension : int
        d: 3 (hard spheres) or 2 (hard disks).
    particles : str
        ``"hard spheres"`` / ``"hard disks"``.
    sphere_area : float
        :math:`S_d = 2\\pi^{d/2}/\\Gamma(d/2)`, area of the unit sphere: :math:`4\\pi`, :math:`2\\pi`.
    ball_volume : float
        :math:`v_d = \\pi^{d/2}/[2^d\\Gamma(d/2+1)]`, volume of a ball of unit diameter:
        :math:`\\pi/6`, :math:`\\pi/4` (:math:`\\phi = v_d n\\sum_i x_i\\sigma_i^d`).
    module_suffix : str
        Suffix of the generated modules of this dimension: ``""`` (``pairs``), ``"_d2"`` (``pairs_d2``).
    default_contact : str
        The contact model used when none is given (a name of :data:`granvisc.contact.MODELS`):
        Carnahan-Starling (eq. (51)) for spheres, Jenkins-Mancini for disks.
    fraction : str
        What :math:`\\phi` is called: ``"volume fraction"`` / ``"area fraction"``.
    nu : str
        The unit frequency of the reduced units (61), as text.
    phi_max, phi_warn : float
        Solid fraction at and above which the input is refused, and above which a warning is
        issued (outside the fluid range where Enskog theory has been tested against
        simulations).  Spheres: the fluid branch ends near freezing (0.494), random close
        packing near 0.64.  Disks: the fluid branch ends near 0.70 (the liquid-hexatic
        transition), random close packing near 0.82.
    dilute_elastic_eta : float
        The first-Sonine :math:`\\eta^*` of one species at :math:`\\phi = 0`, :math:`\\alpha = 1`:
        5/8 (d = 3), 1 (d = 2; the :math:`\\nu_0` of Brey, Dufty, Kim & Santos, PRE 58, 4638 (1998)).
    """

    dimension: int
    particles: str
    sphere_area: float
    ball_volume: float
    module_suffix: str
    default_contact: str
    fraction: str
    nu: str
    phi_max: float
    phi_warn: float
    dilute_elastic_eta: float

    def module(self, stem: str, mp: bool = False) -> str:
        """Full name of the generated module ``stem`` (one of :data:`GENERATED_STEMS`) of this dimension.

        ``mp``: its 50-digit twin (mpmath, ``..._mp``), used by the tests as a reference.
        """
        if stem not in GENERATED_STEMS:
            raise ValueError(f"stem must be one of {list(GENERATED_STEMS)}; got {stem!r}")
        return f"{GENERATED_PACKAGE}.{stem}{self.module_suffix}{'_mp' if mp else ''}"

    @property
    def modules(self) -> tuple:
        """Full names of the generated modules of this dimension, in :data:`GENERATED_STEMS` order."""
        return tuple(self.module(stem) for stem in GENERATED_STEMS)

    @property
    def mp_modules(self) -> tuple:
        """Full names of their 50-digit twins (``..._mp``), same order."""
        return tuple(self.module(stem, mp=True) for stem in GENERATED_STEMS)


#: The table, by dimension.
FACTS = {
    3: DimensionFacts(
        dimension=3,
        particles="hard spheres",
        sphere_area=4.0 * math.pi,
        ball_volume=math.pi / 6.0,
        module_suffix="",
        default_contact="carnahan-starling",
        fraction="volume fraction",
        nu="sqrt(pi) n sigma_12^2 v0",
        phi_max=0.6,
        phi_warn=0.5,
        dilute_elastic_eta=5.0 / 8.0,
    ),
    2: DimensionFacts(
        dimension=2,
        particles="hard disks",
        sphere_area=2.0 * math.pi,
        ball_volume=math.pi / 4.0,
        module_suffix="_d2",
        default_contact="jenkins-mancini",
        fraction="area fraction",
        nu="sqrt(pi) n sigma_12 v0",
        phi_max=0.8,
        phi_warn=0.65,
        dilute_elastic_eta=1.0,
    ),
}
#: The dimensions the library knows: hard disks (2) and hard spheres (3, the seed paper's).
DIMENSIONS = tuple(sorted(FACTS))


def check_dimension(dimension) -> int:
    """``dimension`` as an int, checked to be one of :data:`DIMENSIONS`.

    Raises
    ------
    ValueError
        ``dimension must be 2 (hard disks) or 3 (hard spheres); got ...`` for any other value
        (bools and non-integers included).
    """
    if isinstance(dimension, bool) or not isinstance(dimension, numbers.Integral) or int(dimension) not in FACTS:
        raise ValueError(f"dimension must be 2 (hard disks) or 3 (hard spheres); got {dimension!r}")
    return int(dimension)


def dimension_facts(dimension) -> DimensionFacts:
    """The :class:`DimensionFacts` of ``dimension`` (2 or 3; else the ``ValueError`` of :func:`check_dimension`)."""
    return FACTS[check_dimension(dimension)]
