"""dyngen against Pinocchio's Python bindings on the PUMA 560 URDF and a published URDF (the
UR5 of ../shared/urdf, to its `tool0`). CI installs Pinocchio (`pip install pin==4.1.0`, 94 MB
of wheels) and sets DYNGEN_REQUIRE_PINOCCHIO=1; elsewhere the tests skip without it. The
cases of ../shared/urdf skip where it is absent. The figures of the last run are in
docs/python.md.

Pinocchio's dynamics hold no joint friction: dyngen's friction (the URDF's `<dynamics>`) is
taken out of τ, and added to the torque given to the forward dynamics. The rotor inertias
(Drake's `<drake:rotor_inertia>` and `<drake:gear_ratio>`, which dyngen reads) are given to
Pinocchio as its `armature`, G² I_m."""

import os
import xml.etree.ElementTree as ET

import numpy as np
import pytest

import dyngen
from conftest import SHARED_URDF, robot

if os.environ.get("DYNGEN_REQUIRE_PINOCCHIO") == "1":
    import pinocchio as pin  # CI installs pin==4.1.0: a missing module fails there
else:
    pin = pytest.importorskip("pinocchio")

CASES = [
    (robot("puma560.urdf"), {}, "flange"),
    (os.path.join(SHARED_URDF, "ur5_gripper.urdf"), {"tip": "tool0"}, "tool0"),
    # A fixed-base tree (no end effector to compare).
    (os.path.join(SHARED_URDF, "allegro_right_hand.urdf"), {}, None),
]


def armature(path, pm):
    """G² I_m of each joint from the URDF's Drake transmission tags (0 without)."""
    drake = "{http://drake.mit.edu}"
    arm = np.zeros(pm.nv)
    for t in ET.parse(path).getroot().iter("transmission"):
        joint = t.find("joint").get("name")
        act = t.find("actuator")
        im, g = act.find(drake + "rotor_inertia"), act.find(drake + "gear_ratio")
        if im is not None and pm.existJointName(joint):
            j = pm.joints[pm.getJointId(joint)]
            arm[j.idx_v] = float(im.get("value")) * float(g.get("value") if g is not None else 1) ** 2
    return arm


def rel(a, b):
    a, b = np.asarray(a, float), np.asarray(b, float)
    return float(np.max(np.abs(a - b)) / max(1e-12, np.max(np.abs(b))))


@pytest.mark.parametrize("path,settings,tip", CASES, ids=["puma560", "ur5", "allegro"])
def test_against_pinocchio(path, settings, tip, capsys):
    if not os.path.exists(path):
        pytest.skip(f"{path} absent")
    m = dyngen.Model(path, **settings)
    pm = pin.buildModelFromUrdf(path)
    pm.armature = armature(path, pm)
    if "tip" in settings:
        # The UR5's joints are all on the chain to tool0.
        assert pm.nv == m.n
    d = pm.createData()
    assert [pm.names[i] for i in range(1, pm.njoints)] == m.joints
    rng = np.random.default_rng(5)
    n, N = m.n, 50
    q, v, a, t = (rng.uniform(-1.5, 1.5, (N, n)) for _ in range(4))
    fric = m.friction(v)
    # F_v of each joint, from the friction's slope.
    e = np.eye(n)
    fv = np.array([(m.friction(2 * e[j]) - m.friction(e[j]))[j] for j in range(n)])
    tau = m.inverse_dynamics(q, v, a) - fric
    B = m.inertia(q)
    C = m.coriolis(q, v)
    g = m.gravity(q)
    fd = m.forward_dynamics(q, v, t + fric)
    dq, dv = m.inverse_dynamics_derivatives(q, v, a)
    fq, fvd, minv = m.forward_dynamics_derivatives(q, v, t + fric)
    J = m.jacobian(q)
    T = m.forward_kinematics(q)
    kin = m.kinetic_energy(q, v)
    Y = m.regressor(q, v, a)
    errs = {}
    fid = pm.getFrameId(tip) if tip else None
    for k in range(N):
        worst = lambda key, x, y: errs.__setitem__(key, max(errs.get(key, 0.0), rel(x, y)))
        worst("tau", tau[k], pin.rnea(pm, d, q[k], v[k], a[k]))
        Bp = pin.crba(pm, d, q[k])
        worst("B", B[k], np.triu(Bp) + np.triu(Bp, 1).T)
        worst("C", C[k], pin.computeCoriolisMatrix(pm, d, q[k], v[k]))
        worst("g", g[k], pin.computeGeneralizedGravity(pm, d, q[k]))
        worst("qdd", fd[k], pin.aba(pm, d, q[k], v[k], t[k]))
        pin.computeRNEADerivatives(pm, d, q[k], v[k], a[k])
        worst("dtau_dq", dq[k], d.dtau_dq)
        worst("dtau_dqd", dv[k] - np.diag(fv), d.dtau_dv)
        pin.computeABADerivatives(pm, d, q[k], v[k], t[k])
        worst("dqdd_dq", fq[k], d.ddq_dq)
        # ∂q̈/∂q̇ with friction: −B⁻¹(∂h/∂q̇ + F_v).
        worst("dqdd_dqd", fvd[k] + minv[k] @ np.diag(fv), d.ddq_dv)
        Mi = np.triu(d.Minv) + np.triu(d.Minv, 1).T
        worst("Minv", minv[k], Mi)
        if fid is not None:
            pin.forwardKinematics(pm, d, q[k], v[k])
            pin.updateFramePlacements(pm, d)
            Jp = pin.computeFrameJacobian(pm, d, q[k], fid,
                                          pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
            worst("J", J[k], Jp)
            worst("pose", T[k], d.oMf[fid].homogeneous)
        worst("T", kin[k], pin.computeKineticEnergy(pm, d, q[k], v[k]))
        worst("Ypi", Y[k] @ m.pi - fric[k], pin.rnea(pm, d, q[k], v[k], a[k]))
    with capsys.disabled():
        print(f"\n{os.path.basename(path)}: largest relative error over {N} states: "
              + ", ".join(f"{k} {v:.1e}" for k, v in errs.items()))
    for k, x in errs.items():
        assert x < 1e-9, (k, x)


def test_free_flyer_against_pinocchio(capsys):
    path = os.path.join(SHARED_URDF, "solo12.urdf")
    if not os.path.exists(path):
        pytest.skip(f"{path} absent")
    feet = ["FL_FOOT", "HR_FOOT"]
    m = dyngen.Model(path, floating=True, frames=feet, contacts=feet)
    pm = pin.buildModelFromUrdf(path, pin.JointModelFreeFlyer())
    d = pm.createData()
    assert (pm.nq, pm.nv) == (m.nq, m.nv)
    assert [pm.names[i] for i in range(1, pm.njoints)] == m.joints
    rng = np.random.default_rng(6)
    N = 50
    q = rng.uniform(-1, 1, (N, m.nq))
    q[:, 3:7] /= np.linalg.norm(q[:, 3:7], axis=1, keepdims=True)
    v, a, t = (rng.uniform(-1, 1, (N, m.nv)) for _ in range(3))
    fric = m.nonlinear_effects(q, v) - m.nonlinear_effects(q, 0 * v) - np.einsum(
        "kij,kj->ki", m.coriolis(q, v), v)
    assert np.abs(fric).max() < 1e-12  # Solo-12's URDF declares no friction
    tau, B, C, g = (m.inverse_dynamics(q, v, a), m.inertia(q), m.coriolis(q, v), m.gravity(q))
    fd = m.forward_dynamics(q, v, t)
    dq, dv = m.inverse_dynamics_derivatives(q, v, a)
    fq, fvd, minv = m.forward_dynamics_derivatives(q, v, t)
    fr, ce, cd = m.frames(q, v), m.centroidal(q, v), m.contact_dynamics(q, v, t)
    errs = {}
    for k in range(N):
        worst = lambda key, x, y: errs.__setitem__(key, max(errs.get(key, 0.0), rel(x, y)))
        worst("tau", tau[k], pin.rnea(pm, d, q[k], v[k], a[k]))
        Bp = pin.crba(pm, d, q[k])
        worst("B", B[k], np.triu(Bp) + np.triu(Bp, 1).T)
        worst("C", C[k], pin.computeCoriolisMatrix(pm, d, q[k], v[k]))
        worst("g", g[k], pin.computeGeneralizedGravity(pm, d, q[k]))
        worst("qdd", fd[k], pin.aba(pm, d, q[k], v[k], t[k]))
        pin.computeRNEADerivatives(pm, d, q[k], v[k], a[k])
        worst("dtau_dq", dq[k], d.dtau_dq)
        worst("dtau_dqd", dv[k], d.dtau_dv)
        pin.computeABADerivatives(pm, d, q[k], v[k], t[k])
        worst("dqdd_dq", fq[k], d.ddq_dq)
        worst("dqdd_dqd", fvd[k], d.ddq_dv)
        worst("Minv", minv[k], np.triu(d.Minv) + np.triu(d.Minv, 1).T)
        pin.forwardKinematics(pm, d, q[k], v[k], 0 * v[k])
        pin.updateFramePlacements(pm, d)
        for f in feet:
            fid = pm.getFrameId(f)
            worst("frame pose", fr[f]["pose"][k], d.oMf[fid].homogeneous)
            J = pin.computeFrameJacobian(pm, d, q[k], fid, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
            worst("frame J", fr[f]["J"][k], J)
            pin.forwardKinematics(pm, d, q[k], v[k], 0 * v[k])
            acc = pin.getFrameClassicalAcceleration(pm, d, fid,
                                                    pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
            worst("frame Jdot v", fr[f]["Jdot_qd"][k], acc.vector)
        worst("com", ce["com"][k], pin.centerOfMass(pm, d, q[k]))
        worst("Jcom", ce["Jcom"][k], pin.jacobianCenterOfMass(pm, d, q[k]))
        worst("Ag", ce["Ag"][k], pin.computeCentroidalMap(pm, d, q[k]))
        dAg = pin.computeCentroidalMapTimeVariation(pm, d, q[k], v[k])
        worst("dAg v", ce["dAg_v"][k], dAg @ v[k])
        # The contact dynamics from Pinocchio's B, h and the feet's J, J̇v (linear parts):
        # B q̈ + h = τ + Jᵀ λ, J q̈ + J̇v = 0.
        Bk = pin.crba(pm, d, q[k])
        Bk = np.triu(Bk) + np.triu(Bk, 1).T
        h = pin.nonLinearEffects(pm, d, q[k], v[k])
        pin.forwardKinematics(pm, d, q[k], v[k], 0 * v[k])
        pin.updateFramePlacements(pm, d)
        Jc = np.vstack([pin.computeFrameJacobian(pm, d, q[k], pm.getFrameId(f),
                                                 pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)[:3]
                        for f in feet])
        pin.forwardKinematics(pm, d, q[k], v[k], 0 * v[k])
        gamma = np.concatenate([pin.getFrameClassicalAcceleration(
            pm, d, pm.getFrameId(f), pin.ReferenceFrame.LOCAL_WORLD_ALIGNED).linear
            for f in feet])
        nc = Jc.shape[0]
        K = np.block([[Bk, -Jc.T], [Jc, np.zeros((nc, nc))]])
        sol = np.linalg.solve(K, np.concatenate([t[k] - h, -gamma]))
        worst("contact qdd", cd["qdd"][k], sol[:m.nv])
        worst("contact forces", np.concatenate([cd["forces"][f][k] for f in feet]), sol[m.nv:])
    with capsys.disabled():
        print(f"\nsolo12.urdf (free-flyer): largest relative error over {N} states: "
              + ", ".join(f"{k} {v:.1e}" for k, v in errs.items()))
    for k, x in errs.items():
        assert x < 1e-9, (k, x)
