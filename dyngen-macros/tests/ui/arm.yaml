name: arm
dh: standard
gravity: [0, -9.81, 0]
links:
  - joint: revolute
    a: 1
    alpha: 0
    d: 0
    theta: 0
    mass: 2
    com: [-0.5, 0, 0]
    inertia: [0, 0.1, 0.1, 0, 0, 0]
