# %% [markdown]
# # dyngen from Python: a notebook-style example
#
# Run it as a script (`python docs/python_example.py` from the checkout, after
# `pip install ./dyngen-py`), or open it as a notebook: the `# %%` cells are Jupyter's (VS Code,
# jupytext). It loads a URDF, prints its inertia matrix in LaTeX, simulates the arm falling
# under gravity from one state and from a thousand states at once, and plots the trajectory
# with matplotlib when it is installed (`docs/img/python_puma_fall.png`).

# %%
import os
import time

import numpy as np

import dyngen

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, ".."))
m = dyngen.Model(os.path.join(ROOT, "robots", "puma560.urdf"))
print(m, m.joints)

# %% [markdown]
# ## The inertia matrix in LaTeX
#
# `m.latex(only=["B"])` is the standalone document of `dyngen print --format latex --only B`;
# in Jupyter the model itself renders (its `_repr_latex_` shows B and g). Here, the first
# entries:

# %%
doc = m.latex(only=["B"])
body = doc.split(r"\begin{align*}", 1)[1].split(r"\end{align*}", 1)[0]
print("\n".join(body.strip().splitlines()[:3]))
print(f"... ({len(body.splitlines())} lines)")

# %% [markdown]
# ## A simulated fall
#
# The arm starts at rest, torque-free: q̈ = FD(q, q̇, 0) (friction of the URDF's `<dynamics>`
# included), integrated by RK4 with a 1 ms step for 2 s. The energy lost is what friction
# dissipates.

# %%
def rk4(m, q, qd, tau, dt, steps):
    """RK4 of q̈ = FD(q, q̇, τ); q, qd one state (n,) or N states (N, n)."""
    traj = [q.copy()]
    for _ in range(steps):
        def f(x, v):
            return v, m.forward_dynamics(x, v, tau)
        k1 = f(q, qd)
        k2 = f(q + 0.5 * dt * k1[0], qd + 0.5 * dt * k1[1])
        k3 = f(q + 0.5 * dt * k2[0], qd + 0.5 * dt * k2[1])
        k4 = f(q + dt * k3[0], qd + dt * k3[1])
        q = q + dt / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0])
        qd = qd + dt / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1])
        traj.append(q.copy())
    return np.array(traj), qd


n, dt, steps = m.n, 1e-3, 2000
q0 = np.array([0.0, 0.5, 0.3, 0.0, 0.4, 0.0])
t0 = time.perf_counter()
traj, qd_end = rk4(m, q0, np.zeros(n), np.zeros(n), dt, steps)
one = time.perf_counter() - t0
E = lambda q, qd: m.kinetic_energy(q, qd) + m.potential_energy(q)
print(f"one state: {steps} RK4 steps in {one:.2f} s; "
      f"E(0) = {E(q0, np.zeros(n)):.3f} J, E(end) = {E(traj[-1], qd_end):.3f} J")

# %% [markdown]
# The same integration for 1000 initial states at once: every call takes (1000, 6) arrays,
# so the Python loop runs once per step for all of them.

# %%
rng = np.random.default_rng(0)
Q0 = q0 + rng.normal(0, 0.05, (1000, n))
t0 = time.perf_counter()
trajs, _ = rk4(m, Q0, np.zeros_like(Q0), np.zeros_like(Q0), dt, steps)
many = time.perf_counter() - t0
print(f"1000 states: {steps} RK4 steps in {many:.2f} s ({many / one:.1f} x the time of one)")

# %% [markdown]
# ## The plot

# %%
try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    plt = None
    print("matplotlib is not installed: no plot")
if plt is not None:
    t = np.arange(steps + 1) * dt
    fig, ax = plt.subplots(figsize=(7, 4))
    for j in range(n):
        ax.plot(t, traj[:, j], label=m.joints[j])
        lo, hi = np.percentile(trajs[:, :, j], [5, 95], axis=1)
        ax.fill_between(t, lo, hi, alpha=0.15)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("q [rad]")
    ax.set_title("PUMA 560 (URDF), torque-free from rest; bands: 1000 perturbed starts")
    ax.legend(fontsize=8)
    fig.tight_layout()
    out = os.path.join(HERE, "img", "python_puma_fall.png")
    fig.savefig(out, dpi=100)
    print("wrote", os.path.relpath(out, ROOT))
