"""The paper's figures (Kan & Haraguchi 1984), recomputed: ``shallowmass reproduce``.

- :mod:`~shallowmass.paper.registry`: :data:`FIGURES` and the :func:`figure` decorator;
- :mod:`~shallowmass.paper.green_figures`: Figs. 3, 4 (Green-function representations);
- :mod:`~shallowmass.paper.body_figures`: Figs. 6, 7, 9, 10 and the paper-vs-solver table;
- :mod:`~shallowmass.paper.plotting`: the paper's plots;
- :mod:`~shallowmass.paper.reproduce`: :func:`~shallowmass.paper.reproduce.reproduce`,
  which runs them.

The figure modules import the registry, the runner imports the figure modules: the
arrows point one way. Names are imported on first use.
"""
from .._lazy import lazy_exports

_EXPORTS = {"FIGURES": "registry", "figure": "registry"}
__all__ = sorted(_EXPORTS)
__getattr__, __dir__ = lazy_exports(__name__, globals(), _EXPORTS)
