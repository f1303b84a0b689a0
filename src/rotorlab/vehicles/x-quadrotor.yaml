# A standard X-configuration quadrotor with motor-speed inputs: the vehicle most multirotor users
# bring. One rigid body on a free joint and four propeller loads (thrust k_f w^2, drag torque
# k_m w^2, alternating spin). Numbers: the Crazyflie 2.0 nano quadcopter. Mass, arm length, k_f and
# k_m as shipped by RotorPy 3.0.0 (rotorpy/vehicles/crazyflie_params.py: mass, d, k_eta, k_m; it
# cites J. Foerster, "System identification of the Crazyflie 2.0 nano quadrocopter", BSc thesis,
# ETH Zurich, 2015, and infers k_eta from 14.5 g of thrust at 2500 rad/s). The inertia is
# Foerster's identified one (1.395e-5, 1.436e-5, 2.173e-5 kg m^2): RotorPy's (1.43e-5, 1.43e-5,
# 2.89e-5) has Izz > Ixx + Iyy, which no mass distribution has (rotorlab refuses it).
# RotorPy: S. Folk, J. Paulos, V. Kumar, "RotorPy: A Python-based multirotor simulator with
# aerodynamics for education and research", arXiv:2306.04485, 2023.
# Axes: body FRD (x forward, y right, z down), world NED. Rotor numbering and spin as RotorPy:
#   1 front-left  (+x, -y)  clockwise seen from above        (spin -1 about the thrust axis -z)
#   2 front-right (+x, +y)  counterclockwise seen from above (spin +1)
#   3 rear-right  (-x, +y)  clockwise                        (spin -1)
#   4 rear-left   (-x, -y)  counterclockwise                 (spin +1)
# Arm d = 0.043 m, rotor hubs at (+-d/sqrt2, +-d/sqrt2, 0) = +-0.03040559159 m from the centre of mass.
name: x-quadrotor
description: >
  Standard X quadrotor (Crazyflie 2.0 values, 30 g, 43 mm arms): one rigid body, four rotors with
  thrust k_f w^2 and drag torque k_m w^2, alternating spin; inputs are the four motor speeds
  w1..w4 [rad/s], defaulting to the hover speed sqrt(m g / (4 k_f)). 6 degrees of freedom.
gravity: g
parameters:
  - {name: g, value: 9.80665, unit: m/s^2, description: Gravitational acceleration (standard)}
  - {name: mass, value: 0.03, unit: kg, description: "Vehicle mass (RotorPy crazyflie_params)"}
  - {name: Ixx, value: 1.395e-5, unit: kg m^2, description: "Roll inertia about the centre of mass (Foerster 2015)"}
  - {name: Iyy, value: 1.436e-5, unit: kg m^2, description: "Pitch inertia about the centre of mass (Foerster 2015)"}
  - {name: Izz, value: 2.173e-5, unit: kg m^2, description: "Yaw inertia about the centre of mass (Foerster 2015)"}
  - {name: k_f, value: 2.3e-8, unit: N/(rad/s)^2, description: "Rotor thrust coefficient (Foerster 2015, via RotorPy k_eta)"}
  - {name: k_m, value: 7.8e-10, unit: N m/(rad/s)^2, description: "Rotor drag-torque coefficient (RotorPy k_m)"}
inputs:
  - {name: w1, default: 1788.2451, unit: rad/s, bounds: [0.0, 2500.0], description: "Motor speed, rotor 1 front-left (clockwise from above)"}
  - {name: w2, default: 1788.2451, unit: rad/s, bounds: [0.0, 2500.0], description: "Motor speed, rotor 2 front-right (counterclockwise)"}
  - {name: w3, default: 1788.2451, unit: rad/s, bounds: [0.0, 2500.0], description: "Motor speed, rotor 3 rear-right (clockwise)"}
  - {name: w4, default: 1788.2451, unit: rad/s, bounds: [0.0, 2500.0], description: "Motor speed, rotor 4 rear-left (counterclockwise)"}
bodies:
  - name: frame
    mass: mass
    inertia: {ixx: Ixx, iyy: Iyy, izz: Izz}
    points:
      rotor1: [0.03040559159, -0.03040559159, 0.0]
      rotor2: [0.03040559159, 0.03040559159, 0.0]
      rotor3: [-0.03040559159, 0.03040559159, 0.0]
      rotor4: [-0.03040559159, -0.03040559159, 0.0]
joints:
  - {name: base, type: free, parent: world, child: frame}
loads:
  - {type: propeller, name: rotor1, body: frame, point: rotor1, axis: -z, speed: w1, thrust_coefficient: k_f, torque_coefficient: k_m, spin: -1}
  - {type: propeller, name: rotor2, body: frame, point: rotor2, axis: -z, speed: w2, thrust_coefficient: k_f, torque_coefficient: k_m, spin: 1}
  - {type: propeller, name: rotor3, body: frame, point: rotor3, axis: -z, speed: w3, thrust_coefficient: k_f, torque_coefficient: k_m, spin: -1}
  - {type: propeller, name: rotor4, body: frame, point: rotor4, axis: -z, speed: w4, thrust_coefficient: k_f, torque_coefficient: k_m, spin: 1}
simulation:
  duration: 2.0
  dt: 0.001
  initial_state: {base.z: -1.0}
  plot: [base.z, base.vz, base.roll, base.pitch, base.yaw]
