"""Generic plotting helpers for every package (the paper's figures: shallowmass.paper;
maneuver's scenarios and command line). matplotlib is imported inside the functions
(Agg backend) so that importing shallowmass never needs a display or matplotlib."""


def pyplot():
    """matplotlib.pyplot on the Agg backend (imported here, on first use, not with the package).

    Returns
    -------
    module
        ``matplotlib.pyplot``.
    """
    import matplotlib

    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt

    return plt


def save_figure_atomic(fig, path, dpi=120):
    """Write a matplotlib figure as PNG to ``path`` atomically (shallowmass.fileio).

    Parameters
    ----------
    fig : matplotlib.figure.Figure
    path : str or path-like
    dpi : int
        Resolution [dots per inch].
    """
    from .fileio import atomic_path

    with atomic_path(path) as tmp:
        fig.savefig(tmp, format="png", dpi=dpi)
