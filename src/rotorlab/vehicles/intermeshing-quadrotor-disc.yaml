# Intermeshing quadrotor helicopter of seed 000, disc (rotor-averaged) mode: the same vehicle as
# intermeshing-quadrotor.yaml with the four rotors as rotor_disc loads on one rigid body (the
# fuselage plus the four rotors' masses and azimuth-averaged inertias, about the common centre of
# mass) and quasi-steady first-harmonic flapping (flapping:), so it runs fast. The teetering rotor
# with spring k_r maps onto two blades with a central hinge (e = 0) and a spring K_beta = k_r/2
# each, I_beta = m_b R^2/3, S_beta = m_b R/2 (derivation: docs/intermeshing-quadrotor.md). The
# blade-element integrals are in closed form (integration: closed_form, second-order small-angle
# theory: rotorlab.aero.disc_closed_form) and one Newton step of the flap/inflow balance; with
# integration: quadrature (12 x 8 points, four steps) the same rotors differ by the amounts in
# docs/intermeshing-quadrotor.md, "Disc mode".
# Frames, layout, rotation senses and the flight control block: as the blade-resolved preset; the
# hub points are measured from the common centre of mass, 0.03125 m above the fuselage's.
name: intermeshing-quadrotor-disc
description: >
  Seed 000's intermeshing quadrotor helicopter in disc mode: one rigid body (6.4 kg) and four
  rotor_disc loads (820 mm, two blades, 1800 rpm, shafts inclined 12 deg outward, counter-rotating
  intermeshing pairs in tandem) with quasi-steady teeter flapping; the paper's rate feedback and
  mixing as derived signals. 6 degrees of freedom.
gravity: g
parameters:
  - {name: g, value: 9.80665, unit: m/s^2, description: Gravitational acceleration}
  - {name: rho, value: 1.225, unit: kg/m^3, description: Air density (ISA sea level)}
  - {name: K_pr, value: 0.0, unit: rad s/rad, description: "Roll-rate feedback gain, eq. (28) (0: feedback off)"}
  - {name: K_pp, value: 0.0, unit: rad s/rad, description: "Pitch-rate feedback gain, eq. (29) (0: feedback off)"}
  - {name: K_py, value: 0.0, unit: rad s/rad, description: "Yaw-rate feedback gain, eq. (30) (0: feedback off)"}
  - {name: theta_trim, value: 0.123413, unit: rad, description: "Collective pitch at zero servo input (servo offset): the blade-resolved hover trim, 7.071 deg"}
  - {name: servo_scale, value: 1.0, unit: rad/rad, description: Collective pitch per unit servo input}
  - {name: mass, value: 6.4, unit: kg, description: "Total mass (Table I): fuselage 5.4 kg and four 0.25 kg rotors"}
  - {name: Ixx, value: 0.112032, unit: kg m^2, description: Roll inertia of the whole vehicle about its centre of mass (rotors azimuth-averaged)}
  - {name: Iyy, value: 0.584588, unit: kg m^2, description: Pitch inertia of the whole vehicle}
  - {name: Izz, value: 0.571075, unit: kg m^2, description: Yaw inertia of the whole vehicle}
  - {name: K_beta, value: 10.0, unit: N m/rad, description: "Flap spring per blade, k_r/2 (teeter spring k_r = 20 N m/rad)"}
  - {name: I_beta, value: 0.005043, unit: kg m^2, description: "Blade flap inertia about the rotor centre, m_b R^2/3"}
  - {name: S_beta, value: 0.01845, unit: kg m, description: "Blade first mass moment about the rotor centre, m_b R/2"}
inputs:
  - {name: rotor_speed, default: 188.49556, unit: rad/s, description: "Common rotor speed Omega (1800 rpm; the drive shaft links all four rotors)"}
  - {name: aileron, default: 0.0, unit: rad, description: "Aileron channel (> 0: roll right, left rotors 1 and 3 up)"}
  - {name: elevator, default: 0.0, unit: rad, description: "Elevator channel (> 0: nose up, front rotors 1 and 2 up)"}
  - {name: rudder, default: 0.0, unit: rad, description: "Rudder channel (> 0: nose right, counterclockwise rotors 2 and 3 up)"}
  - {name: pitch, default: 0.0, unit: rad, description: "Pitch (collective) channel (> 0: all four collectives up, climb)"}
derived:
  - {name: aileron_fb, unit: rad, description: "Aileron after roll-rate feedback, eq. (28)",
     terms: [{of: aileron}, {of: base.wx, gain: [-1, K_pr]}]}
  - {name: elevator_fb, unit: rad, description: "Elevator after pitch-rate feedback, eq. (29)",
     terms: [{of: elevator}, {of: base.wy, gain: [-1, K_pp]}]}
  - {name: rudder_fb, unit: rad, description: "Rudder after yaw-rate feedback, eq. (30)",
     terms: [{of: rudder}, {of: base.wz, gain: [-1, K_py]}]}
  - {name: u_r1, unit: rad, description: "Servo input of rotor 1, eq. (31)",
     terms: [{of: aileron_fb}, {of: elevator_fb}, {of: rudder_fb, gain: -1}, {of: pitch}]}
  - {name: u_r2, unit: rad, description: "Servo input of rotor 2, eq. (32)",
     terms: [{of: aileron_fb, gain: -1}, {of: elevator_fb}, {of: rudder_fb}, {of: pitch}]}
  - {name: u_r3, unit: rad, description: "Servo input of rotor 3, eq. (33)",
     terms: [{of: aileron_fb}, {of: elevator_fb, gain: -1}, {of: rudder_fb}, {of: pitch}]}
  - {name: u_r4, unit: rad, description: "Servo input of rotor 4, eq. (34)",
     terms: [{of: aileron_fb, gain: -1}, {of: elevator_fb, gain: -1}, {of: rudder_fb, gain: -1}, {of: pitch}]}
  - {name: theta_r1, unit: rad, description: Collective pitch of rotor 1 (servo offset and scale), offset: theta_trim, terms: [{of: u_r1, gain: servo_scale}]}
  - {name: theta_r2, unit: rad, description: Collective pitch of rotor 2, offset: theta_trim, terms: [{of: u_r2, gain: servo_scale}]}
  - {name: theta_r3, unit: rad, description: Collective pitch of rotor 3, offset: theta_trim, terms: [{of: u_r3, gain: servo_scale}]}
  - {name: theta_r4, unit: rad, description: Collective pitch of rotor 4, offset: theta_trim, terms: [{of: u_r4, gain: servo_scale}]}
bodies:
  - name: fuselage
    mass: mass
    inertia: {ixx: Ixx, iyy: Iyy, izz: Izz}
    points:
      hub1: [0.42, -0.10, -0.16875]
      hub2: [0.42, 0.10, -0.16875]
      hub3: [-0.42, -0.10, -0.16875]
      hub4: [-0.42, 0.10, -0.16875]
joints:
  - {name: base, type: free, parent: world, child: fuselage}
loads:
  - type: rotor_disc
    name: rotor1                  # front left: shaft inclined 12 deg to the left, clockwise seen from above
    body: fuselage
    hub_point: hub1
    hub_rotation: [{axis: x, angle_deg: -12}]
    rotor: &rotor_cw
      {blades: 2, radius: 0.41, root_cutout: 0.15, chord: 0.05, twist: 0.0, rotation: 1,
       airfoil: {lift_slope: 5.7, cd0: 0.015, cd2: 0.0}}
    rotor_speed: rotor_speed
    collective: theta_r1
    density: rho
    inflow: uniform
    integration: closed_form
    flapping: {hinge_offset: 0.0, stiffness: K_beta, blade_inertia: I_beta, blade_first_moment: S_beta, iterations: 1}
  - type: rotor_disc
    name: rotor2                  # front right: shaft inclined 12 deg to the right, counterclockwise seen from above
    body: fuselage
    hub_point: hub2
    hub_rotation: [{axis: x, angle_deg: 12}]
    rotor: &rotor_ccw
      {blades: 2, radius: 0.41, root_cutout: 0.15, chord: 0.05, twist: 0.0, rotation: -1,
       airfoil: {lift_slope: 5.7, cd0: 0.015, cd2: 0.0}}
    rotor_speed: rotor_speed
    collective: theta_r2
    density: rho
    inflow: uniform
    integration: closed_form
    flapping: {hinge_offset: 0.0, stiffness: K_beta, blade_inertia: I_beta, blade_first_moment: S_beta, iterations: 1}
  - type: rotor_disc
    name: rotor3                  # rear left: shaft inclined 12 deg to the left, counterclockwise seen from above
    body: fuselage
    hub_point: hub3
    hub_rotation: [{axis: x, angle_deg: -12}]
    rotor: *rotor_ccw
    rotor_speed: rotor_speed
    collective: theta_r3
    density: rho
    inflow: uniform
    integration: closed_form
    flapping: {hinge_offset: 0.0, stiffness: K_beta, blade_inertia: I_beta, blade_first_moment: S_beta, iterations: 1}
  - type: rotor_disc
    name: rotor4                  # rear right: shaft inclined 12 deg to the right, clockwise seen from above
    body: fuselage
    hub_point: hub4
    hub_rotation: [{axis: x, angle_deg: 12}]
    rotor: *rotor_cw
    rotor_speed: rotor_speed
    collective: theta_r4
    density: rho
    inflow: uniform
    integration: closed_form
    flapping: {hinge_offset: 0.0, stiffness: K_beta, blade_inertia: I_beta, blade_first_moment: S_beta, iterations: 1}
simulation:
  duration: 10.0
  dt: 0.002
  initial_state: {base.z: -10.0}
  plot: [base.wx, base.wy, base.wz, base.roll, base.pitch, base.yaw]
