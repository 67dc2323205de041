"""Shallow-water factor tables k_ij(L/B, B/d, h/d): from the BEM to a ship's added masses.

The pipeline, one module each (arrows point down only):

- :mod:`~shallowmass.tables.sweep`  solve ellipsoid cells over (L/B, B/d, h/d) with the BEM
  (imported in the workers only) into a table; :mod:`~shallowmass.tables.hull` the same
  on a ship's own hull mesh;
- :mod:`~shallowmass.tables.format` the Dataset layout, its checks and content hash;
  :mod:`~shallowmass.tables.io` netCDF / CSV files; :mod:`~shallowmass.tables.squat`
  the optional squat variables;
- :mod:`~shallowmass.tables.interpolation` the one cubic Hermite in depth and the
  bilinear weights; :mod:`~shallowmass.tables.ktable` :class:`KTable` over those, and
  :func:`load_table`; :mod:`~shallowmass.tables.leave_one_out` the study that chose
  the scheme;
- :mod:`~shallowmass.tables.estimate` a real ship from the ellipsoid charts with the
  paper's C_b shift (:func:`cb_shift`, eq. 3.9).

Importing this package is light (pathlib only): every name below is imported on first
use, so ``maneuver`` can locate the default table (:data:`DEFAULT_TABLE`) without xarray,
and nothing here imports shallowmass.bem, shallowmass.green or numba.
"""
import pathlib

from .. import LIMITS  # noqa: F401  (the one definition; re-exported for table users)
from .._lazy import lazy_exports

DATA_DIR = pathlib.Path(__file__).resolve().parent.parent / "data"
#: The shipped default table (``load_table()``).
DEFAULT_TABLE = DATA_DIR / "k_table_default.nc"
#: The shipped copy of the Fig. 10 transcription (``KTable.from_paper_csv()``).
PAPER_CSV = DATA_DIR / "kan_haraguchi_1984_fig10.csv"

_EXPORTS = {
    **dict.fromkeys(("KTable", "load_table"), "ktable"),
    **dict.fromkeys(("FORMAT_NAME", "FORMAT_VERSION", "MODE_NAMES", "FIGURE_OF", "CSV_COLUMNS",
                     "HEAVE_ZERO_REASON", "PAPER_PANELS", "normalize_pair", "pair_mode_name", "check_limit",
                     "content_hash", "make_dataset", "validate", "cell_undefined"), "format"),
    **dict.fromkeys(("read_dataset", "write_dataset", "csv_rows", "csv_text", "paper_dataset"), "io"),
    **dict.fromkeys(("H_SCHEMES", "SINGLE_NODE_RTOL", "hermite_segment", "DepthColumn"), "interpolation"),
    **dict.fromkeys(("leave_one_out_h", "leave_one_out_ratio"), "leave_one_out"),
    **dict.fromkeys(("estimate_ship", "effective_h_over_d", "cb_shift"), "estimate"),
    **dict.fromkeys(("has_squat", "squat_coefficient"), "squat"),
    **dict.fromkeys(("SweepSpec", "run_sweep"), "sweep"),
    "hull_table": "hull",
}
__all__ = ["DATA_DIR", "DEFAULT_TABLE", "LIMITS", "PAPER_CSV", *sorted(_EXPORTS)]
__getattr__, __dir__ = lazy_exports(__name__, globals(), _EXPORTS)
