"""Issue 10, section 2: sweeps survive kills, relative paths and idle clusters, and the
output location is checked before any work. Fault tests run real processes (slow)."""
import os
import pathlib
import signal
import subprocess
import sys
import time
import warnings

import pytest

from shallowmass import fileio
from shallowmass.cli import main
from shallowmass.errors import InputError
from shallowmass.tables.executors import shared_cache
from shallowmass.tables.sweep import CacheWarning, SweepSpec, run_sweep
from shallowmass.tables import load_table

ROOT = pathlib.Path(__file__).resolve().parents[1]
TESTS = pathlib.Path(__file__).resolve().parent
SPEC = SweepSpec(L_over_B=(4.0,), B_over_d=(2.0,), h_over_d=(1.5,))


def _env(**extra):
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(ROOT), str(TESTS), env.get("PYTHONPATH", "")])
    env.update(extra)
    return env


def _children(pid):
    """PIDs whose parent is ``pid`` (Linux /proc)."""
    out = []
    for d in pathlib.Path("/proc").iterdir():
        if d.name.isdigit():
            try:
                stat = (d / "stat").read_text()
            except OSError:
                continue
            if int(stat.rsplit(")", 1)[1].split()[1]) == pid:
                out.append(int(d.name))
    return out


def _alive(pid):
    try:
        state = pathlib.Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except OSError:
        return False
    return state != "Z"


TABLE_ARGS = ["-m", "shallowmass.cli", "table", "--L-over-B", "4", "6", "--B-over-d", "2", "--h-over-d",
              "1.5", "2", "3", "--resolution", "16", "--workers", "2", "--no-progress"]


# ---- output location, before any solving ------------------------------------------
@pytest.mark.parametrize("out,needle", [
    (".", "--out = '.' is a directory"),
    ("", "--out is empty"),
    ("{file}/k.nc", "is not a directory, so the file cannot be written there"),
])
def test_out_is_checked_before_solving(tmp_path, monkeypatch, capsys, out, needle):
    (tmp_path / "file").write_text("x")
    called = []
    monkeypatch.setattr("shallowmass.tables.sweep.run_sweep", lambda *a, **k: called.append(1))
    monkeypatch.chdir(tmp_path)
    argv = ["table", "--out", out.format(file=tmp_path / "file"), "--L-over-B", "4", "--B-over-d", "2",
            "--h-over-d", "2", "--resolution", "8", "--workers", "1", "--no-progress"]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and needle in err[0] and called == []


def test_csv_location_is_checked_too(tmp_path, monkeypatch, capsys):
    monkeypatch.setattr("shallowmass.tables.sweep.run_sweep", lambda *a, **k: pytest.fail("solved"))
    assert main(["table", "--out", str(tmp_path / "k.nc"), "--csv", str(tmp_path), "--no-progress"]) == 2
    assert "--csv = " in capsys.readouterr().err


# ---- stale temporaries ------------------------------------------------------------
def test_stale_temporaries_of_killed_writers_are_removed(tmp_path):
    target = tmp_path / "k.nc"
    code = ("import os, signal, sys; from shallowmass.fileio import atomic_path\n"
            "with atomic_path(sys.argv[1]) as tmp:\n"
            "    open(tmp, 'wb').write(b'')\n"
            "    os.kill(os.getpid(), signal.SIGKILL)\n")
    subprocess.run([sys.executable, "-c", code, str(target)], env=_env(), check=False)
    left = [p.name for p in tmp_path.iterdir()]
    assert len(left) == 1 and left[0].startswith(".k.nc.") and left[0].endswith(".nc")
    legacy_old = tmp_path / ".k.nc.abcd1234.nc"   # a leftover of the older naming, 2 h old
    legacy_new = tmp_path / ".k.nc.wxyz9876.nc"   # ... and a fresh one (may be live): kept
    alive = tmp_path / f".k.nc.{fileio._host_tag()}.{os.getpid()}.qwer5678.nc"  # a live writer: kept
    for p in (legacy_old, legacy_new, alive):
        p.write_bytes(b"")
    os.utime(legacy_old, (time.time() - 7200, time.time() - 7200))
    load_table().save(target)
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(["k.nc", legacy_new.name, alive.name])


# ---- Dask: idle scheduler, relative cache -------------------------------------------
def test_scheduler_without_workers_times_out_with_a_clear_message(capsys):
    distributed = pytest.importorskip("dask.distributed")
    with distributed.LocalCluster(n_workers=0, processes=False, dashboard_address=None) as cluster:
        addr = cluster.scheduler_address
        t0 = time.perf_counter()
        with pytest.raises(InputError, match=rf"scheduler = '{addr}' has 0 workers after waiting 2 s"):
            run_sweep(SPEC, solver=_fake(), scheduler=addr, scheduler_timeout=2.0, progress=False)
        assert time.perf_counter() - t0 < 30.0
        argv = ["table", "--out", "/tmp/never.nc", "--L-over-B", "4", "--B-over-d", "2", "--h-over-d", "2",
                "--scheduler", addr, "--scheduler-timeout", "1", "--no-progress"]
        assert main(argv) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and "0 workers" in err[0] and "--scheduler-timeout" in err[0]


def test_unreachable_scheduler_is_a_clear_error():
    pytest.importorskip("dask.distributed")
    with pytest.raises(InputError, match="no Dask scheduler answered within 1 s"):
        run_sweep(SPEC, solver=_fake(), scheduler="tcp://127.0.0.1:9", scheduler_timeout=1.0, progress=False)


def _fake():
    import test_sweep

    return test_sweep.fake_solver


@pytest.mark.slow
def test_relative_cache_with_workers_elsewhere(tmp_path, monkeypatch):
    # the worker runs in another directory: a relative --cache must still land in the
    # client's ./relcache (resolved on the client), and a rerun must solve nothing
    distributed = pytest.importorskip("dask.distributed")
    client_dir, worker_dir = tmp_path / "client", tmp_path / "worker"
    client_dir.mkdir()
    worker_dir.mkdir()
    monkeypatch.chdir(client_dir)
    with distributed.LocalCluster(n_workers=0, processes=True, host="127.0.0.1", protocol="tcp://",
                                  dashboard_address=None) as cluster:
        w = subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_worker", cluster.scheduler_address,
                              "--nthreads", "1", "--nworkers", "1", "--no-dashboard"],
                             cwd=worker_dir, env=_env(), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        try:
            run_sweep(SPEC, solver=_fake(), scheduler=cluster.scheduler_address, cache="relcache",
                      scheduler_timeout=60.0, progress=False)
            files = sorted((client_dir / "relcache").glob("cell-*.json"))
            assert len(files) == 2  # h/d 1.5 and deep water
            assert not (worker_dir / "relcache").exists()
            with warnings.catch_warnings():
                warnings.simplefilter("error")  # no cache warning: the directory is shared
                mtimes = [f.stat().st_mtime_ns for f in files]
                run_sweep(SPEC, solver=_fake(), scheduler=cluster.scheduler_address, cache="relcache",
                          progress=False)
            assert [f.stat().st_mtime_ns for f in files] == mtimes  # read, not solved again
        finally:
            w.terminate()
            w.wait(30)


def test_unshared_cache_is_reported_and_written_by_the_client(tmp_path):
    class Client:  # the scheduler's answer when one worker does not see the directory
        def run(self, fn, path, token):
            assert (pathlib.Path(path) / token).is_file()  # the probe exists on the client
            return {"tcp://10.0.0.2:4000": ("other-host", False), "tcp://10.0.0.3:4000": ("h3", True)}

    with pytest.warns(CacheWarning, match=r"not visible from 1 of 2 Dask workers .*other-host"):
        assert shared_cache(Client(), tmp_path) is None
    assert list(tmp_path.iterdir()) == []  # the probe file is removed


# ---- kills and Ctrl-C ---------------------------------------------------------------
def _wait_for(pred, timeout):
    t0 = time.time()
    while time.time() - t0 < timeout:
        if pred():
            return True
        time.sleep(0.2)
    return False


@pytest.mark.slow
def test_workers_end_when_the_parent_is_killed(tmp_path):
    p = subprocess.Popen([sys.executable, *TABLE_ARGS, "--out", str(tmp_path / "k.nc")], cwd=tmp_path,
                         env=_env(), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        # two workers (the resource tracker may be a third child): wait until they compute
        assert _wait_for(lambda: len(_children(p.pid)) >= 2, 60), "workers did not start"
        time.sleep(3.0)
        kids = _children(p.pid)
        p.kill()
        p.wait(10)
        gone = _wait_for(lambda: not any(_alive(k) for k in kids), 20)
        assert gone, f"still running after 20 s: {[k for k in kids if _alive(k)]}"
    finally:
        if p.poll() is None:
            p.kill()


@pytest.mark.slow
def test_ctrl_c_prints_one_line_and_exits_130(tmp_path):
    # 18 cells (2 L/B x (8 depths + deep water)), not TABLE_ARGS' 8: with warm kernels on a
    # loaded machine the 7 cells left after the first could all finish before the signal
    # arrived (seen once in a full run: exit 0, the table written)
    args = [*TABLE_ARGS[:TABLE_ARGS.index("--resolution")], "4", "5", "6", "8", "10",
            *TABLE_ARGS[TABLE_ARGS.index("--resolution"):]]
    cache = tmp_path / "cache"
    p = subprocess.Popen([sys.executable, *args, "--out", str(tmp_path / "k.nc"), "--cache", str(cache)],
                         cwd=tmp_path, env=_env(), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                         start_new_session=True)
    try:
        assert _wait_for(lambda: cache.is_dir() and any(cache.glob("cell-*.json")), 120), "no cell finished"
        kids = _children(p.pid)
        os.killpg(p.pid, signal.SIGINT)  # what a terminal's Ctrl-C does: the whole group
        out, err = p.communicate(timeout=60)
    finally:
        if p.poll() is None:
            os.killpg(p.pid, signal.SIGKILL)
    assert p.returncode == 130
    lines = err.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in err, err
    saved = len(list(cache.glob("cell-*.json")))
    assert f"interrupted: {saved} of 18 cells are saved in the cache {cache}" in lines[0]
    assert "rerun the same command to resume" in lines[0]
    assert not (tmp_path / "k.nc").exists()
    assert _wait_for(lambda: not any(_alive(k) for k in kids), 20)
