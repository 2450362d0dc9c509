#!/usr/bin/env python3
"""Writes the model file of ../shared/pinocchio-bench/pin_tree_bench.cpp for a URDF tree, as
Pinocchio loads it (its README gives the format). Needs Pinocchio's Python package.

usage: V/bin/python scripts/pin_tree_model.py URDF OUT.txt [--floating] [--frames L1,L2,...]
"""
import argparse
import numpy as np
import pinocchio as pin

ap = argparse.ArgumentParser()
ap.add_argument("urdf")
ap.add_argument("out")
ap.add_argument("--floating", action="store_true")
ap.add_argument("--frames", default="")
a = ap.parse_args()
model = (pin.buildModelFromUrdf(a.urdf, pin.JointModelFreeFlyer()) if a.floating
         else pin.buildModelFromUrdf(a.urdf))
data = model.createData()
kinds = {"JointModelFreeFlyer": "FF", "JointModelRX": "RX", "JointModelRY": "RY",
         "JointModelRZ": "RZ", "JointModelPX": "PX", "JointModelPY": "PY", "JointModelPZ": "PZ",
         "JointModelRevoluteUnaligned": "RU", "JointModelPrismaticUnaligned": "PU",
         "JointModelRUBX": "RUBX", "JointModelRUBY": "RUBY", "JointModelRUBZ": "RUBZ",
         "JointModelRevoluteUnboundedUnaligned": "RUBU"}
f = lambda xs: " ".join(repr(float(x)) for x in xs)
lines = [f"tree {model.name or 'robot'} {model.njoints - 1} {model.nq} {model.nv}",
         f(model.gravity.linear)]
for i in range(1, model.njoints):
    j = model.joints[i]
    kind = kinds[j.shortname()]
    ax = getattr(j.extract(), "axis", np.zeros(3)) if kind in ("RU", "PU", "RUBU") else np.zeros(3)
    P = model.jointPlacements[i]
    I = model.inertias[i]
    Ic = I.inertia
    lines.append(" ".join([model.names[i], kind, f(ax), str(model.parents[i]),
                           f(P.rotation.flatten()), f(P.translation), repr(float(I.mass)),
                           f(I.lever), f([Ic[0, 0], Ic[1, 1], Ic[2, 2], Ic[0, 1], Ic[1, 2],
                                          Ic[0, 2]])]))
rng = np.random.default_rng(0)
q = pin.randomConfiguration(model, -np.ones(model.nq), np.ones(model.nq))
v, acc = rng.uniform(-1, 1, model.nv), rng.uniform(-1, 1, model.nv)
pin.forwardKinematics(model, data, q)
pin.updateFramePlacements(model, data)
names = [x for x in a.frames.split(",") if x]
lines.append(f"frames {len(names)}")
for name in names:
    k = model.getFrameId(name)
    fr = model.frames[k]
    lines.append(" ".join([name, str(fr.parentJoint), f(fr.placement.rotation.flatten()),
                           f(fr.placement.translation), f(data.oMf[k].translation)]))
lines += [f(q), f(v), f(acc), f(pin.rnea(model, data, q, v, acc))]
open(a.out, "w").write("\n".join(lines) + "\n")
