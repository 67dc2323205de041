"""Former location of :mod:`shallowmass.paper.body_figures`, kept so that existing imports work.

``import shallowmass.reproduce_paper`` gives that module itself (one module object;
importing it registers the body figures, as before).
"""
import sys

from .paper import body_figures as _module

sys.modules[__name__] = _module
