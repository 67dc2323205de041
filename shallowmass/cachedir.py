"""Where the distribution keeps its caches: never inside the installed packages.

An installed package directory is read-only at run time. Writing into it (numba's
default is ``__pycache__`` next to the source) leaves files that ``pip uninstall``
does not know about; the leftover folder then shadows a later editable install and
breaks every import. So every cache of ``shallowmass``, ``maneuver`` and ``envs`` —
numba's compiled kernels, CasADi Functions, compiled C libraries — lives under one
user cache directory:

1. ``$SHALLOWMASS_CACHE`` if set (absolute or relative to the working directory);
2. else the platform's user cache directory + ``shallowmass``:
   ``$XDG_CACHE_HOME/shallowmass`` or ``~/.cache/shallowmass`` (Linux and other POSIX),
   ``~/Library/Caches/shallowmass`` (macOS), ``%LOCALAPPDATA%\\shallowmass\\Cache`` (Windows).

Subdirectories (``numba/``, ``casadi/``, ``envs/``) are created on demand with
``exist_ok``; every writer puts a complete file in place with ``os.replace``, so
concurrent processes sharing the directory never read half a file. Deleting the
directory is always safe: its contents are rebuilt when needed.
"""
from __future__ import annotations

import os
import pathlib
import sys

__all__ = ["cache_root", "cache_dir", "ENV_VAR"]

#: environment variable that overrides the cache location
ENV_VAR = "SHALLOWMASS_CACHE"


def cache_root() -> pathlib.Path:
    """The cache directory of the distribution; not created by this call.

    ``$SHALLOWMASS_CACHE`` (``~`` expanded, made absolute against the working
    directory) when set and not empty; else the platform's user cache directory +
    ``shallowmass`` (see the module docstring). A relative ``$XDG_CACHE_HOME`` is
    ignored, as the XDG specification asks.

    Returns
    -------
    pathlib.Path
        The absolute cache root.
    """
    env = os.environ.get(ENV_VAR)
    if env:
        return pathlib.Path(env).expanduser().absolute()
    home = pathlib.Path.home()
    if sys.platform == "win32":
        base = os.environ.get("LOCALAPPDATA")
        return (pathlib.Path(base) if base else home / "AppData" / "Local") / "shallowmass" / "Cache"
    if sys.platform == "darwin":
        return home / "Library" / "Caches" / "shallowmass"
    xdg = os.environ.get("XDG_CACHE_HOME")
    base = pathlib.Path(xdg) if xdg and os.path.isabs(xdg) else home / ".cache"
    return base / "shallowmass"


def cache_dir(*parts: str, create: bool = True) -> pathlib.Path:
    """A subdirectory of the cache root, created with its parents unless asked not to.

    Parameters
    ----------
    *parts : str
        Path components below :func:`cache_root`, e.g. ``"numba"`` or
        ``"casadi", "v3"``; none gives the root itself.
    create : bool, optional
        Create the directory (``mkdir(parents=True, exist_ok=True)``, safe when
        several processes race). Default True.

    Returns
    -------
    pathlib.Path
        ``cache_root() / parts...``.

    Raises
    ------
    OSError
        If the directory cannot be created; the message names the directory and the
        variable :data:`ENV_VAR` that moves it.
    """
    path = cache_root().joinpath(*parts)
    if create:
        try:
            path.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise OSError(f"cannot create the cache directory {path} ({exc.strerror or exc}); "
                          f"set {ENV_VAR} to a writable directory") from None
    return path
