"""Speed of the complete shallow-water model against the code before it (issue 8), same run.

    python3 benchmarks/bench_shallow_model.py [--baseline-ref 7c43b48] [--repeat 5]

The baseline is checked out with ``git worktree add`` into a temporary directory; each
case runs in a fresh subprocess pinned to one CPU, alternating new / baseline, best of
``--repeat``. Cases: (1) ``turning(model, rudder_deg=35, h_over_d=1.2)`` in-process with
a built model (the baseline's default model: added masses only; the new default: the
complete model); (2) HeadingControl-v0 single environment, steps/s (CasADi VM);
(3) the batched HeadingControl (256 envs, VM), env-steps/s. Printed: both figures and the
ratio new/baseline (issue 8 target: within 20 %). The instruction counts of the environment
step Function and of the right-hand side that CVODES evaluates are load-independent.
"""
from __future__ import annotations

import argparse
import json
import os
import pathlib
import subprocess
import sys
import tempfile

ROOT = pathlib.Path(__file__).resolve().parents[1]

SNIPPETS = {
    # deterministic, load-independent: CasADi instructions of the environment's step
    # Function (7 RK4 substeps, CSE) and of the right-hand side CVODES evaluates
    "env_step_instructions": """
from envs.ship_model import get_core
print(get_core().step.n_instructions())
""",
    "rhs_instructions": """
from maneuver.model import MMGModel
from maneuver.simulate import Integrators
m = MMGModel("kvlcc2")
f = getattr(m, "dynamics_c", None) or m.dynamics
print(f.n_instructions())
""",
    "turning_ms": """
import time, os
os.sched_setaffinity(0, {0})
from maneuver.model import MMGModel
from maneuver.maneuvers import turning
from maneuver.simulate import Integrators
m = MMGModel("kvlcc2"); ig = Integrators(m)
turning(m, rudder_deg=35.0, h_over_d=1.2, integrators=ig)
best = 1e9
for _ in range(5):
    t = time.perf_counter(); turning(m, rudder_deg=35.0, h_over_d=1.2, integrators=ig)
    best = min(best, time.perf_counter() - t)
print(best * 1e3)
""",
    "single_steps_per_s": """
import time, os
os.sched_setaffinity(0, {0})
import numpy as np, envs
from envs.heading import HeadingControlEnv
env = HeadingControlEnv(); env.reset(seed=0)
a = np.zeros(1, np.float32)
n = 0; t = time.perf_counter()
while time.perf_counter() - t < 2.0:
    _, _, term, trunc, _ = env.step(a); n += 1
    if term or trunc: env.reset()
print(n / (time.perf_counter() - t))
""",
    "batched_env_steps_per_s": """
import time, os
os.sched_setaffinity(0, {0})
import numpy as np
from envs.vector import HeadingControlVectorEnv
env = HeadingControlVectorEnv(num_envs=256, backend="vm"); env.reset(seed=0)
a = np.zeros((256, 1), np.float32)
n = 0; t = time.perf_counter()
while time.perf_counter() - t < 2.0:
    env.step(a); n += 1
print(n * 256 / (time.perf_counter() - t))
""",
}


def _run(tree, code):
    env = dict(os.environ, PYTHONPATH=str(tree), OMP_NUM_THREADS="1", OPENBLAS_NUM_THREADS="1")
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, cwd=tempfile.gettempdir())
    if out.returncode != 0:
        raise RuntimeError(out.stderr[-2000:])
    return float(out.stdout.strip().splitlines()[-1])


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--baseline-ref", default="7c43b48", help="git ref of the baseline (default: before issue 8)")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args(argv)
    base = pathlib.Path(tempfile.mkdtemp(prefix="bench-base-")) / "tree"
    subprocess.run(["git", "-C", str(ROOT), "worktree", "add", "--detach", str(base), args.baseline_ref],
                   check=True, capture_output=True)
    try:
        res = {}
        for case, code in SNIPPETS.items():
            new, old = [], []
            for _ in range(args.repeat):
                new.append(_run(ROOT, code))
                old.append(_run(base, code))
            pick = min if case.endswith(("_ms", "_instructions")) else max
            res[case] = {"new": pick(new), "baseline": pick(old), "ratio_new_over_baseline": pick(new) / pick(old)}
    finally:
        subprocess.run(["git", "-C", str(ROOT), "worktree", "remove", "--force", str(base)], capture_output=True)
    if args.json:
        print(json.dumps(res, indent=2))
    else:
        for case, r in res.items():
            print(f"{case:26s} new {r['new']:12.1f}  baseline {r['baseline']:12.1f}  ratio {r['ratio_new_over_baseline']:.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
