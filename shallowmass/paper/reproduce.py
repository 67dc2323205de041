"""``shallowmass reproduce``: recompute the paper's figures into a directory.

Runs the figures of the registry (:mod:`shallowmass.paper.registry`) in registration
order: the Green-function Figs. 3 and 4 (:mod:`~shallowmass.paper.green_figures`,
registered when this module is imported) and the body results, Figs. 6, 7, 9, 10 and
the paper-vs-solver table (:mod:`~shallowmass.paper.body_figures`, imported when
:func:`reproduce` runs, so that importing this module stays light). To add a figure,
register a function with :func:`~shallowmass.paper.registry.figure` in a module that
this runner imports.
"""
import os
import time

from ..errors import InputError
from . import green_figures  # noqa: F401  (registers fig3, fig4)
from . import registry


def reproduce(out_dir, figures=None, progress=None):
    """Run the registered figures into ``out_dir``.

    Parameters
    ----------
    out_dir : str or path-like
        Output directory (created if missing).
    figures : sequence of str, optional
        Names to run (default: all, in registration order).
    progress : callable, optional
        Called with one line of text per finished figure.

    Returns
    -------
    dict
        name -> list of written paths.

    Raises
    ------
    InputError
        For an unknown figure name (the message lists the valid ones).
    """
    from . import body_figures  # noqa: F401  (registers fig6 ... paper_vs_solver; needs xarray)

    registered = registry.FIGURES
    names = list(registered) if figures is None else list(figures)
    unknown = [n for n in names if n not in registered]
    if unknown:
        raise InputError(f"figures = {unknown} unknown; valid: {list(registered)}")
    done = {}
    for name in names:
        t0 = time.perf_counter()
        done[name] = registered[name](out_dir)
        if progress is not None:
            files = ", ".join(os.path.basename(p) for p in done[name])
            progress(f"{name}: wrote {files} in {time.perf_counter() - t0:.1f} s")
    return done
