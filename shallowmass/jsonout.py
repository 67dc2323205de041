"""JSON output conventions shared by every command of the distribution (docs/conventions.md).

* Deep water: ``"h_over_d": null`` together with ``"deep": true`` (finite depth:
  the number and ``"deep": false``); a depth in metres of deep water is ``null`` too.
  JSON has no infinity, and a string "inf" in one row and a number in the next is
  what a reader should never have to handle.
* Undefined or unavailable numbers (NaN in the API): ``null``.
"""
from __future__ import annotations

import math

__all__ = ["depth_fields", "json_ready"]


def depth_fields(h_over_d) -> dict:
    """The JSON depth fields of one row: the ratio, or null with ``"deep": true``.

    Parameters
    ----------
    h_over_d : float
        Water depth over draft h/d [-]; ``inf`` is deep water.

    Returns
    -------
    dict
        ``{"h_over_d": None, "deep": True}`` for h/d = inf, else
        ``{"h_over_d": float(h_over_d), "deep": False}``.

    Raises
    ------
    TypeError, ValueError
        If ``h_over_d`` is not convertible by ``float()``.
    """
    h = float(h_over_d)
    deep = math.isinf(h)
    return {"h_over_d": None if deep else h, "deep": deep}


def json_ready(obj):
    """A copy of ``obj`` that ``json.dumps`` writes without NaN or Infinity.

    NaN and ±inf floats become None, recursively through dicts, lists and tuples
    (tuples become lists). A dict that holds a numeric ``h_over_d`` but no ``"deep"``
    key also gets ``"deep"``: true when ``h_over_d`` is infinite (it is then written
    as null), false otherwise, so that deep water is never a bare null.

    Parameters
    ----------
    obj : object
        A float, dict, list, tuple or any other value (returned as is).

    Returns
    -------
    object
        The cleaned copy (the same object for values that need no change).
    """
    if isinstance(obj, float):
        return obj if math.isfinite(obj) else None
    if isinstance(obj, dict):
        out = {k: json_ready(v) for k, v in obj.items()}
        if "h_over_d" in obj and isinstance(obj["h_over_d"], (int, float)) and "deep" not in obj:
            out["deep"] = math.isinf(obj["h_over_d"])
        return out
    if isinstance(obj, (list, tuple)):
        return [json_ready(v) for v in obj]
    return obj
