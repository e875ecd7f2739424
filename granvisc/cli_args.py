"""The mixture flags of the command lines (``granvisc``, ``esmc run``, ``esmc sweep``), declared once.

``--mass-ratio --size-ratio --x1`` (binary shorthand) or ``--masses --diameters
--fractions`` (any number of species), ``--phi``, ``--alpha`` and ``--dimension`` (3 spheres,
2 disks).  Their argparse
default is None (a flag given overrides a sweep spec's ``[mixture]``; unset, the
command applies its defaults); the help texts print the defaults the command
passes, read from ``granvisc.defaults`` / ``esmc.defaults``.
"""

from __future__ import annotations

import argparse

from .mixture import DIAMETER_MAX, DIMENSIONS, PHI_LIMITS, PHI_MAX

__all__ = ["MIXTURE_FLAGS", "MIXTURE_TITLE", "floats", "add_mixture_args", "mixture_kwargs"]

#: The argparse destinations of the mixture flags.
MIXTURE_FLAGS = ("mass_ratio", "size_ratio", "x1", "masses", "diameters", "fractions", "phi", "alpha", "dimension")
#: Title of the group of the flags in ``--help``.
MIXTURE_TITLE = "mixture (binary shorthand, or --masses/--diameters/--fractions for any s)"
_SHORTHAND = ("mass_ratio", "size_ratio", "x1")
_PER_SPECIES = ("masses", "diameters", "fractions")


def floats(text):
    """``"4,1,2"`` -> ``[4.0, 1.0, 2.0]`` (argparse type of the per-species flags)."""
    try:
        return [float(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected comma-separated numbers, got {text!r}") from None


def add_mixture_args(parser, defaults: dict | None = None, *, title: str = MIXTURE_TITLE, notes: dict | None = None):
    """Declare the mixture flags on ``parser`` (in an argument group titled ``title``); returns the group.

    Parameters
    ----------
    parser : argparse.ArgumentParser
    defaults : dict, optional
        The values the command uses for flags not given (e.g. ``granvisc.defaults.FIG5_MIXTURE``):
        printed in the help as ``(default V)``.  Not argparse defaults (those are None).
    title : str
        The group's title in ``--help``.
    notes : dict, optional
        Flag destination -> text printed instead of a default (e.g. "required").
    """
    d, n = defaults or {}, notes or {}

    def tail(k):
        if k in n:
            return f" ({n[k]})"
        return f" (default {d[k]:g})" if k in d else ""

    g = parser.add_argument_group(title)
    g.add_argument("--mass-ratio", type=float, default=None, help="m1/m2 > 0" + tail("mass_ratio"))
    g.add_argument("--size-ratio", type=float, default=None, help=f"sigma1/sigma2 in [{1 / DIAMETER_MAX:g}, {DIAMETER_MAX:g}]" + tail("size_ratio"))
    g.add_argument("--x1", type=float, default=None, help="mole fraction of species 1 in [0, 1]" + tail("x1"))
    g.add_argument("--masses", type=floats, default=None, help="comma-separated masses, e.g. 4,1,2")
    g.add_argument("--diameters", type=floats, default=None, help="comma-separated diameters")
    g.add_argument("--fractions", type=floats, default=None, help="comma-separated mole fractions (sum 1)")
    g.add_argument("--phi", type=float, default=None,
                   help=f"total solid fraction in [0, {PHI_MAX:g}) (disks: area fraction in [0, {PHI_LIMITS[2][0]:g}))"
                   + tail("phi"))
    g.add_argument("--alpha", type=float, default=None, help="restitution coefficient in (0, 1]" + tail("alpha"))
    g.add_argument("--dimension", type=int, default=None, choices=sorted(DIMENSIONS),
                   help="3 (hard spheres, default) or 2 (hard disks)")
    return g


def mixture_kwargs(args, defaults: dict) -> dict:
    """:class:`granvisc.Mixture` keyword arguments from the flags in ``args``, ``defaults`` for those not given.

    The per-species flags exclude the shorthand ones (``ValueError`` naming both forms);
    with them only the lists given are passed (the others default as in :class:`granvisc.Mixture`).
    """
    kw = {k: defaults[k] if getattr(args, k) is None else getattr(args, k) for k in ("phi", "alpha")}
    if getattr(args, "dimension", None) is not None:
        kw["dimension"] = args.dimension
    if any(getattr(args, k) is not None for k in _PER_SPECIES):
        if any(getattr(args, k) is not None for k in _SHORTHAND):
            raise ValueError("give either --mass-ratio/--size-ratio/--x1 or --masses/--diameters/--fractions, not both")
        kw.update({k: getattr(args, k) for k in _PER_SPECIES if getattr(args, k) is not None})
    else:
        kw.update({k: defaults[k] if getattr(args, k) is None else getattr(args, k) for k in _SHORTHAND})
    return kw
