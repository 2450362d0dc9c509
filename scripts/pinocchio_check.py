#!/usr/bin/env python3
"""Compares `dyngen eval` with Pinocchio on a URDF tree, fixed or floating (issue 29, item 8).

Needs Pinocchio's Python package (`python3 -m venv V && V/bin/pip install pin numpy`; CI does
not install it: CI checks against the independent reference of the tests). Prints the largest
relative error of each quantity at one random state (the derivatives with `--derivatives`, the
forward dynamics at a random `--tau`).

usage: V/bin/python scripts/pinocchio_check.py DYNGEN URDF [--floating] [--frames L1,L2,...]
"""
import argparse, json, subprocess
import numpy as np
import pinocchio as pin

ap = argparse.ArgumentParser()
ap.add_argument("dyngen")
ap.add_argument("urdf")
ap.add_argument("--floating", action="store_true")
ap.add_argument("--frames", default="")
ap.add_argument("--contacts", default="")
ap.add_argument("--lock", default="", help="joints held at 0 in both (mimic followers)")
ap.add_argument("--mimic", action="store_true", help="Pinocchio's mimic joints (followers coupled)")
ap.add_argument("--seed", type=int, default=1)
a = ap.parse_args()
model = (pin.buildModelFromUrdf(a.urdf, pin.JointModelFreeFlyer(), mimic=a.mimic) if a.floating
         else pin.buildModelFromUrdf(a.urdf, mimic=a.mimic))
locked = [j for j in a.lock.split(",") if j]
if locked:
    model = pin.buildReducedModel(model, [model.getJointId(j) for j in locked],
                                  pin.neutral(model))
data = model.createData()
rng = np.random.default_rng(a.seed)
# dyngen's q: the base's 7, then one angle per joint; Pinocchio's: a continuous joint as
# (cos, sin).
theta = []
q = np.zeros(model.nq)
for i in range(1, model.njoints):
    j = model.joints[i]
    if a.floating and i == 1:
        x = rng.uniform(-1, 1, 7)
        x[3:7] /= np.linalg.norm(x[3:7])
        q[:7] = x
        theta += list(x)
    elif j.nv == 0:
        continue  # a mimic follower: no coordinate of its own
    elif j.nq == 2:
        t = rng.uniform(-1, 1)
        q[j.idx_q:j.idx_q + 2] = [np.cos(t), np.sin(t)]
        theta.append(t)
    else:
        t = rng.uniform(-1, 1)
        q[j.idx_q] = t
        theta.append(t)
v, acc, tau = (rng.uniform(-1, 1, model.nv) for _ in range(3))
arg = lambda x: ",".join(repr(float(t)) for t in x)
cmd = [a.dyngen, "eval", a.urdf, f"--q={arg(theta)}", f"--qd={arg(v)}", f"--qdd={arg(acc)}",
       f"--tau={arg(tau)}", "--derivatives"] + [f"--lock={j}=0" for j in locked]
if a.floating:
    cmd += ["--floating"]
frames = [f for f in a.frames.split(",") if f]
if frames:
    cmd += ["--frames", ",".join(frames)]
contacts = [f for f in a.contacts.split(",") if f]
if contacts:
    cmd += ["--contacts", ",".join(contacts)]
out = subprocess.run(cmd, capture_output=True, text=True)
if out.returncode:
    raise SystemExit(out.stderr)
d = json.loads(out.stdout)
rel = lambda x, y: float(np.max(np.abs(np.array(x) - y)) / max(1e-12, np.max(np.abs(y))))
names = [model.names[i] for i in range(1, model.njoints)
         if model.joints[i].nv > 0 and not (a.floating and i == 1)]
got = d["joints"][1:] if a.floating else d["joints"]
print("joint order", "same" if names == got else f"differs: {names} vs {got}")
B = pin.crba(model, data, q)
B = np.triu(B) + np.triu(B, 1).T
print("tau", rel(d["tau"], pin.rnea(model, data, q, v, acc)))
print("B", rel(d["B"], B))
print("g", rel(d["g"], pin.computeGeneralizedGravity(model, data, q)))
if a.floating:
    print("h", rel(d["h"], pin.nonLinearEffects(model, data, q, v)))
def check(name, f):
    """Prints f()'s figures, or that Pinocchio cannot (its mimic joints: no aba, derivatives)."""
    try:
        print(name, *f())
    except RuntimeError as e:
        print(name, "n/a:", str(e).split(".")[0])


if a.mimic:
    # (Pinocchio's computeCoriolisMatrix ignores mimic couplings: C v = h - g instead.)
    h = pin.nonLinearEffects(model, data, q, v)
    g0 = pin.computeGeneralizedGravity(model, data, q)
    print("C v", rel(np.array(d["C"]) @ v, h - g0))
else:
    print("C", rel(d["C"], pin.computeCoriolisMatrix(model, data, q, v)))
check("qdd", lambda: [rel(d["qdd"], pin.aba(model, data, q, v, tau))])
check("dtau_dq", lambda: (lambda r: [rel(d["dtau_dq"], r[0]), "dtau_dqd", rel(d["dtau_dqd"], r[1])])(
    pin.computeRNEADerivatives(model, data, q, v, acc)))
check("dqdd_dq", lambda: (lambda r: [rel(d["dqdd_dq"], r[0]), "dqdd_dqd", rel(d["dqdd_dqd"], r[1])])(
    pin.computeABADerivatives(model, data, q, v, tau)))
if "com" in d:
    print("com", rel(d["com"], pin.centerOfMass(model, data, q)))
    print("Jcom", rel(d["Jcom"], pin.jacobianCenterOfMass(model, data, q)))
    print("Ag", rel(d["Ag"], pin.ccrba(model, data, q, v)))
    pin.computeCentroidalMomentumTimeVariation(model, data, q, v, np.zeros(model.nv))
    print("dAg_v", rel(d["dAg_v"], data.dhg.vector))
if frames:
    pin.forwardKinematics(model, data, q, v, np.zeros(model.nv))
    pin.computeJointJacobians(model, data, q)
    pin.updateFramePlacements(model, data)
    for f in frames:
        i = model.getFrameId(f)
        J = pin.getFrameJacobian(model, data, i, pin.LOCAL_WORLD_ALIGNED)
        drift = pin.getFrameClassicalAcceleration(model, data, i, pin.LOCAL_WORLD_ALIGNED).vector
        x = d["frames"][f]
        print(f, "pose", rel(x["pose"], data.oMf[i].homogeneous), "J", rel(x["J"], J),
              "drift", rel(x["Jdot_qd"], drift))
if contacts:
    # The KKT system from Pinocchio's M, h, frame Jacobians and classical accelerations.
    M = pin.crba(model, data, q)
    M = np.triu(M) + np.triu(M, 1).T
    h = pin.nonLinearEffects(model, data, q, v)
    pin.forwardKinematics(model, data, q, v, np.zeros(model.nv))
    pin.computeJointJacobians(model, data, q)
    pin.updateFramePlacements(model, data)
    Js, gs = [], []
    for f in contacts:
        i = model.getFrameId(f)
        Js.append(pin.getFrameJacobian(model, data, i, pin.LOCAL_WORLD_ALIGNED)[:3])
        gs.append(pin.getFrameClassicalAcceleration(model, data, i, pin.LOCAL_WORLD_ALIGNED).linear)
    J, gam = np.vstack(Js), np.concatenate(gs)
    k = J.shape[0]
    K = np.block([[M, J.T], [J, np.zeros((k, k))]])
    x = np.linalg.solve(K, np.concatenate([tau - h, -gam]))
    got = d["contacts"]
    print("contact qdd", rel(got["qdd"], x[:model.nv]), "forces",
          rel(np.concatenate([got["forces"][f] for f in contacts]), -x[model.nv:]))
