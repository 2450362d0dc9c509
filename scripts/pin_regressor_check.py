#!/usr/bin/env python3
"""Compares dyngen's free-flyer regressor Y(q, v, v̇) with Pinocchio's
computeJointTorqueRegressor (issue 29: the floating regressor).

Reads a JSON file written by the tests (tests/tests/floating_regressor.rs):
{"urdf": PATH, "p": P, "states": [{"q": [...], "v": [...], "a": [...], "Y": [NV*P row-major]}]}
with dyngen's columns per body XX, XY, XZ, YY, YZ, ZZ, MX, MY, MZ, M (inertia about the body
frame's origin, first moment m·c, mass), the root body first, then the joints' bodies in
Pinocchio's joint order. Pinocchio's are m, mc_x, mc_y, mc_z, I_xx, I_xy, I_yy, I_xz, I_yz,
I_zz: mapped, not assumed. Prints one JSON line: the largest entry difference relative to the
largest entry of Pinocchio's regressor over the states, and the same for Y π (π from
Pinocchio's own inertias, as toDynamicParameters).

usage: PYTHON scripts/pin_regressor_check.py FILE.json
"""
import json
import sys

import numpy as np
import pinocchio as pin

# dyngen's slot k of a body -> Pinocchio's index in toDynamicParameters().
TO_PIN = [4, 5, 7, 6, 8, 9, 1, 2, 3, 0]

d = json.load(open(sys.argv[1]))
model = pin.buildModelFromUrdf(d["urdf"], pin.JointModelFreeFlyer())
data = model.createData()
nb = model.njoints - 1
p = d["p"]
assert p == 10 * nb, f"dyngen has {p} parameters, Pinocchio {10 * nb}"
pi_pin = np.concatenate([model.inertias[i].toDynamicParameters() for i in range(1, model.njoints)])
# dyngen's columns in Pinocchio's order: col_pin[10 b + TO_PIN[k]] = col_dyngen[10 b + k].
perm = np.zeros(p, dtype=int)
for b in range(nb):
    for k in range(10):
        perm[10 * b + TO_PIN[k]] = 10 * b + k
worst_y = worst_tau = 0.0
for s in d["states"]:
    q, v, a = (np.array(s[k], float) for k in ("q", "v", "a"))
    yp = pin.computeJointTorqueRegressor(model, data, q, v, a)
    yd = np.array(s["Y"], float).reshape(model.nv, p)[:, perm]
    worst_y = max(worst_y, float(np.max(np.abs(yd - yp)) / np.max(np.abs(yp))))
    tau = pin.rnea(model, data, q, v, a)
    worst_tau = max(worst_tau, float(np.max(np.abs(yd @ pi_pin - tau)) / np.max(np.abs(tau))))
print(json.dumps({"Y": worst_y, "Y_pi_vs_rnea": worst_tau, "states": len(d["states"])}))
