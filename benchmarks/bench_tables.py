"""Benchmark of the tables: interpolation cost per call and the default-grid sweep.

    python3 benchmarks/bench_tables.py            # lookups only (seconds)
    python3 benchmarks/bench_tables.py --sweep    # + the whole default grid with the BEM
                                                  #   ("table" resolution, 2 workers) and the
                                                  #   ratio to "high" on a subset, same run
    python3 benchmarks/bench_tables.py --sweep --workers 2 --resolution default

Prints one line per measurement; numbers go to docs/tables.md.
"""
import argparse
import pathlib
import sys
import tempfile
import time

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1]))

from shallowmass.tables import load_table  # noqa: E402


def _per_call(fn, n):
    fn()  # warm caches (column set-up, casadi JIT-free evaluation)
    t0 = time.perf_counter()
    for _ in range(n):
        fn()
    return (time.perf_counter() - t0) / n


def bench_lookups(table_path=None):
    t = load_table(table_path)
    print(f"table: {t.source} ({table_path or 'shipped default'})")
    s = _per_call(lambda: t.k("zero", "22", 6.3, 2.2, 1.7), 20000)
    print(f"KTable.k scalar               : {s * 1e6:8.2f} us/call")
    rng = np.random.default_rng(0)
    for n in (100, 10000):
        LB, Bd, h = rng.uniform(4, 8, n), rng.uniform(2, 3, n), 1 / rng.uniform(0, 1, n)
        v = _per_call(lambda: t.k("zero", "22", LB, Bd, h), max(20, 200000 // n))
        print(f"KTable.k vector n={n:<6d}     : {v * 1e6:8.1f} us/call = {v / n * 1e9:7.1f} ns/point")
    f = t.casadi_function("zero", ("11", "22", "66"), 6.3, 2.2)
    c = _per_call(lambda: f(1.7), 20000)
    print(f"casadi_function (3 modes) DM  : {c * 1e6:8.2f} us/call")
    fm = f.map(1000)
    hs = np.linspace(1.0, 10.0, 1000)
    cm = _per_call(lambda: fm(hs), 200)
    print(f"casadi map(1000)              : {cm / 1000 * 1e9:8.1f} ns/point")
    b = _per_call(lambda: t.casadi_function("zero", ("11", "22", "66"), 6.3, 2.2), 50)
    print(f"casadi_function build          : {b * 1e3:8.2f} ms")


def bench_sweep(workers, resolution, spec=None):
    import os

    from shallowmass.tables.sweep import SweepSpec, run_sweep

    spec = spec or SweepSpec(resolution=resolution)
    print(f"load average before: {os.getloadavg()[0]:.2f}")
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        table = run_sweep(spec, workers=workers, progress=False)
        wall = time.perf_counter() - t0
        table.save(pathlib.Path(tmp) / "t.nc")
    n = len(spec.cells())
    print(f"grid sweep: {n} cells, workers={workers}, resolution={resolution}: {wall:.1f} s wall "
          f"(load average after: {os.getloadavg()[0]:.2f})")
    err = table.dataset["k_error"] / table.dataset["k"]
    finite = np.isfinite(err.values)
    if finite.any():
        print(f"per-cell relative error estimate: max {np.nanmax(np.abs(err.values)) * 100:.3f} %, "
              f"median {np.nanmedian(np.abs(err.values)) * 100:.3f} %")
    return wall


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--sweep", action="store_true")
    p.add_argument("--workers", type=int, default=2)
    p.add_argument("--resolution", default="table")
    p.add_argument("--no-ratio", dest="ratio", action="store_false",
                   help="skip the 'high' vs --resolution comparison on a subset")
    p.add_argument("--table", default=None)
    args = p.parse_args(argv)
    bench_lookups(args.table)
    if args.sweep:
        from shallowmass.tables.sweep import SweepSpec

        res = int(args.resolution) if args.resolution.isdigit() else args.resolution
        bench_sweep(args.workers, res)
        if args.ratio:
            # the previous shipped setting on a subset (one body, all depths), same run
            sub = dict(L_over_B=(6.0,), B_over_d=(2.5,))
            t_new = bench_sweep(args.workers, res, SweepSpec(resolution=res, **sub))
            t_high = bench_sweep(args.workers, "high", SweepSpec(resolution="high", **sub))
            print(f"subset L/B=6, B/d=2.5 (7 cells): high / {res} = {t_high / t_new:.1f}x")


if __name__ == "__main__":
    main()
