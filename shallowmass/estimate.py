"""Former location of :mod:`shallowmass.tables.estimate`, kept so that existing imports work.

``import shallowmass.estimate`` gives that module itself (one module object: its names,
private ones included, and monkeypatching behave as before the move).
"""
import sys

from .tables import estimate as _module

sys.modules[__name__] = _module
