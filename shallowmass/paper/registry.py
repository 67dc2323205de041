"""The figure registry of ``shallowmass reproduce``.

A figure is a function ``fn(out_dir) -> list of written paths`` registered in
:data:`FIGURES` with the :func:`figure` decorator. The figure modules
(:mod:`~shallowmass.paper.green_figures`, :mod:`~shallowmass.paper.body_figures`) import
this module to register; :mod:`~shallowmass.paper.reproduce` imports them and runs the
registry. Nothing here imports a figure module, so the arrows point one way.
"""
import csv
import io

import numpy as np

from ..fileio import write_text_atomic

#: name -> function(out_dir) -> list of paths, in registration order
FIGURES = {}


def figure(name):
    """Decorator registering ``fn(out_dir) -> list[str]`` as figure ``name``.

    Parameters
    ----------
    name : str
        The figure's name on the command line (``shallowmass reproduce --figures``).

    Returns
    -------
    callable
        The decorator (it returns ``fn`` unchanged).

    Raises
    ------
    ValueError
        If ``name`` is registered twice (a programming error, not user input).
    """
    def deco(fn):
        if name in FIGURES:
            raise ValueError(f"figure {name!r} registered twice")
        FIGURES[name] = fn
        return fn
    return deco


def write_csv_atomic(path, columns, names):
    """Write a CSV with a header row ``names`` and one row per point, atomically.

    Parameters
    ----------
    path : str or path-like
    columns : dict
        name -> 1-D array (all of one length).
    names : sequence of str
        The columns to write, in order; floats written with repr (exact round trip).
    """
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(names)
    for row in zip(*(np.asarray(columns[n], dtype=float) for n in names)):
        w.writerow([repr(float(v)) for v in row])
    write_text_atomic(path, buf.getvalue())
