"""Default parameter points shared by granvisc and esmc, named after the figure of the paper they come from.

Garzo & Montanero, PRE 67, 021204 (2003), Fig. 5: "the reduced shear viscosity eta* as a function of
the solid fraction phi for m1/m2 = 4, sigma1/sigma2 = 1 and x1 = 1/2 and three different values of the
restitution coefficient alpha: alpha = 0.9 (solid line and circles), alpha = 0.8 (dashed line and
squares), and alpha = 0.7".  The figure sweeps phi and alpha; the default point is its solid curve
(alpha = 0.9) at phi = 0.2 (the middle of its phi axis, a moderately dense mixture).
"""

from __future__ import annotations

__all__ = ["FIG5_MIXTURE"]

#: Fig. 5's mixture (m1/m2 = 4, sigma1/sigma2 = 1, x1 = 1/2), on its alpha = 0.9 curve at phi = 0.2:
#: keyword arguments of granvisc.Mixture.  The default of ``granvisc`` and of ``esmc run``.
FIG5_MIXTURE = dict(mass_ratio=4.0, size_ratio=1.0, x1=0.5, phi=0.2, alpha=0.9)
