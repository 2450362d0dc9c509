"""Batch and per-call timings of dyngen's Python package on the PUMA 560 (and Pinocchio's
Python `pin.rnea` per call, when Pinocchio is installed).

    python dyngen-py/bench/bench.py [--states 1000000] [--repeat 5]

Prints the best of `repeat` runs of τ for N random states on 1 and 2 threads, and the per-call
time of one state for dyngen and Pinocchio.
"""

import argparse
import os
import time

import numpy as np

import dyngen

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")


def best(f, repeat):
    """The best wall time of `repeat` runs."""
    return best_cpu(f, repeat)[0]


def best_cpu(f, repeat):
    """The best wall time of `repeat` runs, and the process CPU time (all threads) of that
    run: on a machine shared with other work, wall/CPU says whether the threads ran at
    once."""
    runs = []
    for _ in range(repeat):
        c, t = time.process_time(), time.perf_counter()
        f()
        runs.append((time.perf_counter() - t, time.process_time() - c))
    return min(runs)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--states", type=int, default=1_000_000)
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--calls", type=int, default=100_000)
    a = ap.parse_args()
    m = dyngen.Model(os.path.join(ROOT, "robots", "puma560.yaml"))
    rng = np.random.default_rng(1)
    n, N = m.n, a.states
    q, qd, qdd = (rng.uniform(-np.pi, np.pi, (N, n)) for _ in range(3))
    print(f"PUMA 560, {N} states, best of {a.repeat} ({os.cpu_count()} cores seen, "
          f"load average {os.getloadavg()[0]:.1f})")
    for name, args in [
        ("inverse_dynamics", (q, qd, qdd)),
        ("gravity", (q,)),
        ("inertia", (q,)),
        ("forward_dynamics", (q, qd, qdd)),
    ]:
        f = getattr(m, name)
        for th in (1, 2):
            t, cpu = best_cpu(lambda: f(*args, threads=th), a.repeat)
            print(f"  {name:18s} threads={th}: {t:.3f} s wall, {cpu:.3f} s CPU "
                  f"({t / N * 1e9:.0f} ns/state wall, {cpu / N * 1e9:.0f} CPU)")
    q1, qd1, qdd1 = q[0].copy(), qd[0].copy(), qdd[0].copy()
    calls = a.calls
    t = best(lambda: [m.inverse_dynamics(q1, qd1, qdd1) for _ in range(calls)], 3)
    print(f"one state, dyngen m.inverse_dynamics: {t / calls * 1e6:.2f} us/call")
    try:
        import pinocchio as pin
    except ImportError:
        print("pinocchio not installed: no comparison")
        return
    pm = pin.buildModelFromUrdf(os.path.join(ROOT, "robots", "puma560.urdf"))
    d = pm.createData()
    t = best(lambda: [pin.rnea(pm, d, q1, qd1, qdd1) for _ in range(calls)], 3)
    print(f"one state, Pinocchio pin.rnea:        {t / calls * 1e6:.2f} us/call")
    t = best(lambda: [pin.rnea(pm, d, q[k], qd[k], qdd[k]) for k in range(min(N, 200_000))], 1)
    print(f"Pinocchio pin.rnea over {min(N, 200_000)} states in a Python loop: {t:.3f} s")


if __name__ == "__main__":
    main()
