"""Green functions of the finite-depth added-mass problem (Kan & Haraguchi 1984).

f(R, Z; h) is the renormalised image series (2.16). Every representation is a
:class:`GreenFunction` (the public interface; a custom one plugs into ``solve(green=...)``,
recipe in docs/green.md) with ``evaluate(R, Z) -> (f, f_R, f_Z)`` and ``regular(R, Z)``
(f - 1/sqrt(R^2+Z^2)): ImageSeries (reference), ModalSeries (K0 form, reference for R > 0),
InfiniteIntegral (2.20), FiniteIntegralWrong (2.24, demonstration only),
FastGreen (production, numba kernel), DeepGreen (h = inf).
``kernels.f_regular`` is the scalar numba kernel for the solver's loops;
``green_pm`` combines f into G+, G-, G_0, G_inf. Derivation: docs/green.md.
"""
from .._lazy import lazy_exports

# Imported on first use of a name (PEP 562): the solver needs only ``kernels``, not the
# quadrature-based reference representations and their scipy modules (CLI start-up).
_WHERE = {"GreenFunction": "interface", "check_green": "interface", "source_term": "interface",
          "DeepGreen": "series", "FastGreen": "fast", "FiniteIntegralWrong": "integrals", "GreenPair": "images", "ImageSeries": "series", "InfiniteIntegral": "integrals",
          "ModalSeries": "series", "green_pm": "images"}

__all__ = sorted(_WHERE)

__getattr__, __dir__ = lazy_exports(__name__, globals(), _WHERE)
