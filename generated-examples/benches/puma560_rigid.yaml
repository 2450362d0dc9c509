# The PUMA 560 of ../shared/pinocchio-bench/models/puma560.txt (the rigid part of Corke's
# toolbox model, d1 = 0.67183 as in its Python version): no friction, no rotors. The peer
# benchmark (`benches/peers.rs`) times it against Pinocchio and CasADi's generated C.
name: puma560_rigid
dh: standard
gravity: [0, 0, -9.81]
links:
  - {joint: revolute, a: 0, alpha: "pi/2", d: 0.67183, theta: 0, mass: 0, com: [0, 0, 0], inertia: [0, 0.35, 0, 0, 0, 0], inertia_check: false}
  - {joint: revolute, a: 0.4318, alpha: 0, d: 0, theta: 0, mass: 17.4, com: [-0.3638, 0.006, 0.2275], inertia: [0.13, 0.524, 0.539, 0, 0, 0]}
  - {joint: revolute, a: 0.0203, alpha: "-pi/2", d: 0.15005, theta: 0, mass: 4.8, com: [-0.0203, -0.0141, 0.07], inertia: [0.066, 0.086, 0.0125, 0, 0, 0], inertia_check: false}
  - {joint: revolute, a: 0, alpha: "pi/2", d: 0.4318, theta: 0, mass: 0.82, com: [0, 0.019, 0], inertia: [0.0018, 0.0013, 0.0018, 0, 0, 0]}
  - {joint: revolute, a: 0, alpha: "-pi/2", d: 0, theta: 0, mass: 0.34, com: [0, 0, 0], inertia: [0.0003, 0.0004, 0.0003, 0, 0, 0]}
  - {joint: revolute, a: 0, alpha: 0, d: 0, theta: 0, mass: 0.09, com: [0, 0, 0.032], inertia: [0.00015, 0.00015, 4e-5, 0, 0, 0]}
