"""Former location of :mod:`shallowmass.tables.squat`, kept so that existing imports work.

``import shallowmass.squat_table`` gives that module itself (one module object).
"""
import sys

from .tables import squat as _module

sys.modules[__name__] = _module
