"""Former location of the figure registry and runner, kept so that existing imports work.

The code lives in :mod:`shallowmass.paper` (registry, green_figures, body_figures,
reproduce); this module re-exports the names it had. ``FIGURES`` is the registry itself.
"""
from .fileio import write_text_atomic  # noqa: F401
from .paper.green_figures import (FIG3, FIG4, GREEN_COLUMNS, green_comparison,  # noqa: F401
                                  reproduce_fig3, reproduce_fig4)
from .paper.registry import FIGURES, figure, write_csv_atomic  # noqa: F401
from .paper.reproduce import reproduce  # noqa: F401
