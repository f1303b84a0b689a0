# A planar four-bar linkage (crank-rocker, Grashof: 0.1 + 0.4 <= 0.35 + 0.3) swinging under gravity:
# a closed kinematic loop, which only the Lagrange-multiplier formulation describes (docs/formulations.md).
# Plane x-z of the world (NED: z down); every pivot turns about y, so a positive angle raises a link's
# far end. Ground pivots O = (0, 0, 0) and D = (0.4, 0, 0); each link is a uniform rod along its body x
# with its centre of mass at the middle and ends a (-L/2) and b (+L/2). The spanning tree is crank,
# coupler (on the crank) and rocker (on the ground); the joint `loop` closes the loop at the rocker's
# tip. Initial angles: crank 1 rad, coupler 0.638948 rad and rocker 1.789251 rad from x (a closed
# configuration; the model projects the state onto the constraints).
name: four-bar-linkage
description: Planar four-bar linkage (crank 0.1 m, coupler 0.35 m, rocker 0.3 m, ground 0.4 m) under gravity
formulation: lagrange
gravity: g
parameters:
  - {name: g, value: 9.80665, unit: m/s^2, description: Gravitational acceleration}
bodies:
  # rod inertia about the centre: Iyy = Izz = m L^2 / 12, Ixx = m r^2 / 2 with r = 5 mm
  - name: crank
    mass: 0.2
    inertia: {ixx: 2.5e-6, iyy: 1.6666666666667e-4, izz: 1.6666666666667e-4}
    points: {a: [-0.05, 0, 0], b: [0.05, 0, 0]}
  - name: coupler
    mass: 0.5
    inertia: {ixx: 6.25e-6, iyy: 5.1041666666667e-3, izz: 5.1041666666667e-3}
    points: {a: [-0.175, 0, 0], b: [0.175, 0, 0]}
  - name: rocker
    mass: 0.4
    inertia: {ixx: 5.0e-6, iyy: 3.0e-3, izz: 3.0e-3}
    points: {a: [-0.15, 0, 0], b: [0.15, 0, 0]}
joints:
  - {name: crank_pivot, type: revolute, axis: y, parent: world, child: crank, parent_point: [0, 0, 0],
     child_point: a, initial: 1.0}
  - {name: coupler_pin, type: revolute, axis: y, parent: crank, child: coupler, parent_point: b,
     child_point: a, initial: -0.361052}
  - {name: rocker_pivot, type: revolute, axis: y, parent: world, child: rocker, parent_point: [0.4, 0, 0],
     child_point: a, initial: 1.789251}
  - {name: loop, type: revolute, axis: y, parent: coupler, child: rocker, parent_point: b, child_point: b}
simulation:
  duration: 3.0
  dt: 0.001
  plot: [crank_pivot.angle, rocker_pivot.angle, energy.total, constraint.position]
