"""shallowmass: added mass of a floating 3-D body in water of finite depth.

Boundary-element method of Kan & Haraguchi (1984) in the two frequency limits
K = omega^2/g = 0 ("zero": rigid free surface, manoeuvring) and K = infinity
("infinite": phi = 0 on the free surface, collision and hull vibration).

Frames, signs and units: docs/conventions.md.
"""

from ._lazy import lazy_exports

__version__ = "0.1.0"

LIMITS = ("zero", "infinite")

# Public entry points, imported on first use (``import shallowmass`` stays light: no
# numba, xarray or scipy until one of them is used).
_EXPORTS = {
    "solve": "shallowmass.bem", "solve_ellipsoid": "shallowmass.bem",
    "load_table": "shallowmass.tables", "estimate_ship": "shallowmass.tables.estimate",
    "squat": "shallowmass.squat",
}
__all__ = ["LIMITS", "__version__", *sorted(_EXPORTS)]
__getattr__, __dir__ = lazy_exports(__name__, globals(), _EXPORTS)
