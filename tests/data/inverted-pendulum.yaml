# Test vehicle for gain scheduling: a 1 kg rod on a pivot (revolute about y), its centre of mass
# 0.5 m above the pivot when the angle is 0, driven by a torque. I θ'' = m g l sin θ + τ with
# I = I_yy + m l² = 0.26 kg m²: the linearization at θ₀ has the stiffness −m g l cos θ₀, so a gain
# sized for one angle need not hold another (upright is the most unstable).
name: inverted-pendulum
description: A rod balanced on a pivot by a torque (operating-point-dependent dynamics) for gain-scheduling tests.
gravity: 9.80665
inputs:
  - {name: torque, default: 0.0, unit: N m, description: Torque about the pivot axis}
bodies:
  - name: rod
    mass: 1.0
    inertia: {ixx: 0.01, iyy: 0.01, izz: 0.001}
    points: {pivot: [0.0, 0.0, 0.5]}
joints:
  - {name: hinge, type: revolute, parent: world, child: rod, child_point: pivot, axis: y}
loads:
  - {type: torque, body: rod, torque: [0.0, torque, 0.0]}
simulation:
  duration: 5.0
  dt: 0.01
