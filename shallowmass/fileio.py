"""Atomic file writing, shared by every writer of the distribution.

A file is written to a temporary name in its own directory and moved into place with
``os.replace`` only when it is complete, so a reader (or an interrupted sweep) never
sees half a file. The temporary name keeps the real suffix, because some writers
(meshio, matplotlib) choose the format by it.
"""
from __future__ import annotations

import contextlib
import os
import pathlib
import re
import socket
import tempfile
import time


def _usual_mode() -> int:
    # mkstemp creates 0600; a finished file gets what open() would have given it
    umask = os.umask(0)
    os.umask(umask)
    return 0o666 & ~umask


#: A temporary of the old naming (no host and pid) older than this [s] is stale.
STALE_SECONDS = 3600.0


def _host_tag() -> str:
    return re.sub(r"[^A-Za-z0-9-]", "-", socket.gethostname().split(".")[0]) or "host"


def _pid_alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except (PermissionError, OSError):
        return True
    return True


def remove_stale_temporaries(path) -> list:
    """Remove the temporaries that killed atomic writes of ``path`` left behind.

    Two kinds of name are removed, and only names this module makes are touched:
    ``.NAME.HOST.PID.XXXXXXXX.SUFFIX`` of this host whose PID no longer runs, and the
    older naming ``.NAME.XXXXXXXX.SUFFIX`` once older than :data:`STALE_SECONDS`.
    A temporary of another host, or of a process that still runs, is left alone (it
    may be a write in progress).

    Parameters
    ----------
    path : str or os.PathLike
        The final file whose leftover temporaries are removed (it need not exist).

    Returns
    -------
    list of str
        The removed paths (empty if none, or if the directory cannot be listed).

    Notes
    -----
    Errors of the file system (a vanished or unreadable entry) are skipped, never
    raised: cleaning up is a courtesy of the next write, not a condition for it.
    """
    path = pathlib.Path(path)
    suffix = path.suffix or ".tmp"
    head = f".{path.name}."
    new = re.compile(rf"^{re.escape(head)}(?P<host>[A-Za-z0-9-]+)\.(?P<pid>\d+)\.[A-Za-z0-9_]{{8}}{re.escape(suffix)}$")
    old = re.compile(rf"^{re.escape(head)}[A-Za-z0-9_]{{8}}{re.escape(suffix)}$")
    removed = []
    try:
        entries = list(os.scandir(path.parent))
    except OSError:
        return removed
    host, now = _host_tag(), time.time()
    for entry in entries:
        if not entry.name.startswith(head):
            continue
        m = new.match(entry.name)
        try:
            stale = ((m is not None and m["host"] == host and not _pid_alive(int(m["pid"])))
                     or (m is None and old.match(entry.name) is not None
                         and now - entry.stat().st_mtime > STALE_SECONDS))
            if stale and entry.is_file(follow_symlinks=False):
                os.unlink(entry.path)
                removed.append(entry.path)
        except OSError:
            continue
    return removed


def check_writable(path, name="path") -> pathlib.Path:
    """Check that a file can be written at ``path``, before long work starts.

    The name must not be empty nor a directory, and the nearest existing ancestor
    must be a directory in which a file can be created (probed with a temporary file
    that is removed again). Missing parent directories are not created here.

    Parameters
    ----------
    path : str or os.PathLike
        The file to be written; ``~`` is expanded.
    name : str, optional
        Label of the parameter in the error message (e.g. ``"--out"``). Default
        ``"path"``.

    Returns
    -------
    pathlib.Path
        ``path`` with ``~`` expanded.

    Raises
    ------
    InputError
        If ``path`` is empty, is a directory, its nearest existing ancestor is not a
        directory, or no file can be created there (the message names ``name``, the
        value and the reason).
    """
    from .errors import InputError

    if str(path).strip() == "":
        raise InputError(f"{name} is empty; expected a file name such as k_table.nc")
    p = pathlib.Path(path).expanduser()
    if p.is_dir():
        raise InputError(f"{name} = {str(path)!r} is a directory; expected a file name, e.g. {p / 'k_table.nc'}")
    parent = p.parent
    while not parent.exists() and parent != parent.parent:
        parent = parent.parent
    if not parent.is_dir():
        raise InputError(f"{name} = {str(path)!r}: {parent} is not a directory, so the file cannot be written there")
    try:
        fd, probe = tempfile.mkstemp(dir=parent, prefix=f".{p.name}.probe.")
        os.close(fd)
        os.unlink(probe)
    except OSError as exc:
        raise InputError(f"{name} = {str(path)!r}: cannot write in {parent} ({exc.strerror or exc}); choose "
                         "a writable location") from None
    return p


@contextlib.contextmanager
def atomic_path(path):
    """Context manager: write to a temporary beside ``path``, then move it into place.

    When the ``with`` block succeeds the temporary gets the usual file mode (what
    ``open()`` would give under the umask, not mkstemp's 0600) and replaces ``path``
    with ``os.replace``; otherwise it is removed and the exception propagates. The
    temporary is named ``.NAME.HOST.PID.XXXXXXXX.SUFFIX`` and keeps the real suffix
    (meshio and matplotlib choose the format by it), so a later write of the same
    file removes what a killed writer left (:func:`remove_stale_temporaries`, called
    first).

    Parameters
    ----------
    path : str or os.PathLike
        The final file; its directory must exist.

    Yields
    ------
    str
        The temporary path to write the complete file to.

    Raises
    ------
    OSError
        If the temporary cannot be created or the rename fails (from ``tempfile`` or
        ``os.replace``); any exception of the block propagates unchanged.

    Examples
    --------
    >>> with atomic_path("k_table.nc") as tmp:  # doctest: +SKIP
    ...     dataset.to_netcdf(tmp)
    """
    path = pathlib.Path(path)
    remove_stale_temporaries(path)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.{_host_tag()}.{os.getpid()}.",
                               suffix=path.suffix or ".tmp")
    os.close(fd)
    try:
        yield tmp
        os.chmod(tmp, _usual_mode())
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        raise


def write_bytes_atomic(path, data: bytes) -> None:
    """Write ``data`` to ``path`` atomically, flushed to disk before the rename.

    Parameters
    ----------
    path : str or os.PathLike
        The file to write; its directory must exist.
    data : bytes
        The complete contents.

    Raises
    ------
    OSError
        If the file cannot be written (see :func:`atomic_path`); ``path`` is then
        left as it was.
    """
    with atomic_path(path) as tmp:
        with open(tmp, "wb") as fh:
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())


def write_text_atomic(path, text: str) -> None:
    """Write ``text`` to ``path`` atomically, UTF-8 encoded, newlines as given.

    Parameters
    ----------
    path : str or os.PathLike
        The file to write; its directory must exist.
    text : str
        The complete contents.

    Raises
    ------
    OSError
        If the file cannot be written (see :func:`atomic_path`); ``path`` is then
        left as it was.
    """
    write_bytes_atomic(path, text.encode("utf-8"))
