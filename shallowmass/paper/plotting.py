"""Plots of the paper's Green-function figures (Figs. 3, 4). matplotlib is imported on
first use (shallowmass.plotting.pyplot, Agg backend)."""
from ..plotting import pyplot, save_figure_atomic


def plot_green_comparison(columns, xname, title, path):
    """Three panels (f, df/dR, df/dZ) comparing the representations, as the paper's Figs. 3, 4.

    The series f (2.16), the infinite integral f1 (2.20) and the wrong finite integral
    f2 (2.24) against the column ``xname``.

    Parameters
    ----------
    columns : dict
        name -> 1-D array: the CSV's columns (values [1/m], derivatives [1/m^2]).
    xname : str
        "R" or "Z" [m].
    title : str
    path : str or path-like
        PNG file, written atomically.
    """
    plt = pyplot()
    x = columns[xname]
    fig, axes = plt.subplots(1, 3, figsize=(13, 4.2), constrained_layout=True)
    panels = (("f", "f", "f1", "f2", "value [1/m]"), ("f_R", "f_R", "f1_R", "f2_R", "∂/∂R [1/m²]"),
              ("f_Z", "f_Z", "f1_Z", "f2_Z", "∂/∂Z [1/m²]"))
    for ax, (label, a, b, c, ylab) in zip(axes, panels):
        ax.plot(x, columns[a], "k-", lw=1.6, label=f"{a}  series (2.16)")
        step = max(1, len(x) // 25)
        ax.plot(x[::step], columns[b][::step], "o", mfc="none", color="tab:blue", label=f"{b}  infinite integral (2.20)")
        ax.plot(x, columns[c], "--", color="tab:red", lw=1.4, label=f"{c}  finite integral (2.24), wrong")
        ax.set_xlabel(f"{xname} [m]")
        ax.set_ylabel(ylab)
        ax.set_title(label)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.suptitle(title)
    try:
        save_figure_atomic(fig, path)
    finally:
        plt.close(fig)
