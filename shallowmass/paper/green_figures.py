"""The paper's Figs. 3 and 4: the Green-function representations compared.

f from the image series (2.16), f1 from the infinite integral (2.20) and the wrong
finite integral f2 (2.24), with their R and Z derivatives, as CSV and PNG. Registered
as "fig3" and "fig4" on import (:mod:`shallowmass.paper.registry`). Light: no solver,
xarray or matplotlib until a figure is drawn.
"""
import os

import numpy as np

from .registry import figure, write_csv_atomic

GREEN_COLUMNS = ("R", "Z", "f", "f1", "f2", "f_R", "f1_R", "f2_R", "f_Z", "f1_Z", "f2_Z")


def green_comparison(h, R, Z):
    """The three representations of the finite-depth Green function at given points.

    Parameters
    ----------
    h : float
        Water depth [m].
    R, Z : array_like
        Horizontal distance R [m] > 0 and vertical coordinate Z [m] (|Z| <= 4h),
        broadcast together.

    Returns
    -------
    dict
        Columns of GREEN_COLUMNS (1-D arrays): f from the image series (2.16), f1 from
        the infinite integral (2.20), f2 from the wrong finite integral (2.24) [1/m],
        and their R and Z derivatives [1/m^2].
    """
    from ..green import FiniteIntegralWrong, ImageSeries, InfiniteIntegral

    R, Z = np.broadcast_arrays(np.asarray(R, dtype=float), np.asarray(Z, dtype=float))
    cols = {"R": R.ravel(), "Z": Z.ravel()}
    for tag, rep in (("f", ImageSeries(h)), ("f1", InfiniteIntegral(h)), ("f2", FiniteIntegralWrong(h))):
        v, vr, vz = rep.evaluate(cols["R"], cols["Z"])
        d = "" if tag == "f" else tag[1:]
        cols[tag] = v
        cols[f"f{d}_R"] = vr
        cols[f"f{d}_Z"] = vz
    return cols


def _prepare(out_dir):
    out_dir = os.fspath(out_dir)
    os.makedirs(out_dir, exist_ok=True)
    return out_dir


FIG3 = {"h": 10.0, "Z": 1.0, "R_min": 0.1, "R_max": 20.0}
FIG4 = {"h": 10.0, "R": 1.0, "Z_min": 0.0, "Z_max": 20.0}


def _green_figure(out_dir, name, h, R, Z, xname, title):
    """CSV and PNG of :func:`green_comparison` at depth h, points (R, Z) [m]; their paths."""
    out_dir = _prepare(out_dir)
    cols = green_comparison(h, R, Z)
    csv_path = os.path.join(out_dir, f"{name}.csv")
    png_path = os.path.join(out_dir, f"{name}.png")
    write_csv_atomic(csv_path, cols, GREEN_COLUMNS)
    from .plotting import plot_green_comparison

    plot_green_comparison(cols, xname, title, png_path)
    return [csv_path, png_path]


@figure("fig3")
def reproduce_fig3(out_dir, n=200):
    """Fig. 3: h = 10 m, Z = 1 m, R from 0.1 to 20 m: fig3.csv, fig3.png.

    Parameters
    ----------
    out_dir : str or path-like
        Output directory (created if missing).
    n : int
        Number of points along R.

    Returns
    -------
    list of str
        [CSV, PNG].
    """
    R = np.linspace(FIG3["R_min"], FIG3["R_max"], n)
    return _green_figure(out_dir, "fig3", FIG3["h"], R, np.full_like(R, FIG3["Z"]), "R",
                         "Fig. 3: f, f1, f2 and derivatives (Z = 1 m, h = 10 m)")


@figure("fig4")
def reproduce_fig4(out_dir, n=201):
    """Fig. 4: h = 10 m, R = 1 m, Z from 0 to 2h = 20 m: fig4.csv, fig4.png.

    Parameters
    ----------
    out_dir, n
        As :func:`reproduce_fig3` (n points along Z).

    Returns
    -------
    list of str
        [CSV, PNG].
    """
    Z = np.linspace(FIG4["Z_min"], FIG4["Z_max"], n)
    return _green_figure(out_dir, "fig4", FIG4["h"], np.full_like(Z, FIG4["R"]), Z, "Z",
                         "Fig. 4: f, f1, f2 and derivatives (R = 1 m, h = 10 m)")
