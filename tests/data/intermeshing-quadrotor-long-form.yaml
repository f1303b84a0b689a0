# Provenance: src/rotorlab/vehicles/intermeshing-quadrotor.yaml at commit 723821f (before its rotors were written
# once under rotors:), kept as the long-form reference of tests/test_rotor_assembly.py.
# Intermeshing quadrotor helicopter of seed 000 (Suzuki et al.), blade-resolved: five rigid bodies,
# the fuselage on a free joint and four two-bladed teetering rotors, each on a universal joint
# (seed 000, Fig. 6, eqs. 17-22) whose first axis is the prescribed spin Omega about the shaft z
# and whose second is the teeter (flap) about the rotor's x axis with spring k_r and damper c_r
# (Fig. 7, eqs. 26-27). Blade-element loads on both blades of every rotor (rotor_blade, uniform
# momentum inflow; eqs. 24-25 are their closed forms for ideal twist).
# Frames (NED): fuselage x forward, y right, z down, origin at the fuselage centre of mass. Rotors:
# 1 front left, 2 front right, 3 rear left, 4 rear right; hubs 0.42 m fore/aft, 0.10 m left/right,
# 0.20 m above the fuselage centre of mass; every shaft inclined 12 deg outward (left rotors about
# -x, right rotors about +x: the thrust leans away from the centreline, as in Flettner/Kaman
# intermeshing rotors). Rotors 1 and 4 turn clockwise seen from above (spin axis +z of the shaft),
# rotors 2 and 3 counterclockwise (spin axis -z): counter-rotating within each intermeshing pair,
# diagonal pairs alike. Pairs are phased 90 deg apart (azimuths 0, pi/2, pi/2, 0) so that the blades
# of a pair cross the overlap one after the other. Rotor body axes: x the teeter axis, blade A along
# +y, blade B along -y, z down the shaft at zero teeter.
# Flight control (Figs. 8-9, eqs. 28-34) as derived signals: pilot channels aileron, elevator,
# rudder, pitch (inputs), rate feedback K_pr, K_pp, K_py (parameters; 0 = off), mixing to the four
# servo inputs u_r1..u_r4 and collective pitch theta_ri = theta_trim + servo_scale u_ri.
# Values: Table I of seed 000 or estimates derived in docs/intermeshing-quadrotor.md.
name: intermeshing-quadrotor
description: >
  Seed 000's intermeshing quadrotor helicopter (6.4 kg, four 820 mm two-bladed teetering rotors at
  1800 rpm, shafts inclined 12 deg outward, counter-rotating intermeshing pairs in tandem),
  blade-resolved: 5 bodies, 10 degrees of freedom (fuselage 6, teeter 4); collective-only control
  through the paper's rate feedback and mixing.
gravity: g
parameters:
  - {name: g, value: 9.80665, unit: m/s^2, description: Gravitational acceleration}
  - {name: rho, value: 1.225, unit: kg/m^3, description: Air density (ISA sea level)}
  - {name: K_pr, value: 0.0, unit: rad s/rad, description: "Roll-rate feedback gain, eq. (28) (0: feedback off)"}
  - {name: K_pp, value: 0.0, unit: rad s/rad, description: "Pitch-rate feedback gain, eq. (29) (0: feedback off)"}
  - {name: K_py, value: 0.0, unit: rad s/rad, description: "Yaw-rate feedback gain, eq. (30) (0: feedback off)"}
  - {name: theta_trim, value: 0.123413, unit: rad, description: "Collective pitch at zero servo input (servo offset): the blade-resolved hover trim, 7.071 deg"}
  - {name: servo_scale, value: 1.0, unit: rad/rad, description: Collective pitch per unit servo input}
  - {name: m_fuselage, value: 5.4, unit: kg, description: "Fuselage mass (6.4 kg total minus four rotors)"}
  - {name: m_rotor, value: 0.25, unit: kg, description: "Mass of one rotor: two 0.09 kg blades and a 0.07 kg hub"}
  - {name: Ixx_rotor, value: 0.0101022, unit: kg m^2, description: Rotor moment of inertia about the teeter axis x}
  - {name: Iyy_rotor, value: 5.36875e-05, unit: kg m^2, description: Rotor moment of inertia about the span axis y}
  - {name: Izz_rotor, value: 0.0101454, unit: kg m^2, description: Rotor moment of inertia about the shaft z}
  - {name: k_r, value: 20.0, unit: N m/rad, description: Teeter spring stiffness (Fig. 7)}
  - {name: c_r, value: 0.05, unit: N m s/rad, description: Teeter damper (Fig. 7)}
  - {name: lift_slope, value: 5.7, unit: 1/rad, description: "Blade section lift-curve slope a_r (all rotors; identifiable)"}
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
    mass: m_fuselage
    # uniform box 0.85 x 0.21 x 0.25 m (Table I length and width; height an estimate)
    inertia: {ixx: 0.04797, iyy: 0.35325, izz: 0.34497}
    points:
      hub1: [0.42, -0.10, -0.20]
      hub2: [0.42, 0.10, -0.20]
      hub3: [-0.42, -0.10, -0.20]
      hub4: [-0.42, 0.10, -0.20]
  - {name: rotor1, mass: m_rotor, inertia: {ixx: Ixx_rotor, iyy: Iyy_rotor, izz: Izz_rotor}}   # front left
  - {name: rotor2, mass: m_rotor, inertia: {ixx: Ixx_rotor, iyy: Iyy_rotor, izz: Izz_rotor}}   # front right
  - {name: rotor3, mass: m_rotor, inertia: {ixx: Ixx_rotor, iyy: Iyy_rotor, izz: Izz_rotor}}   # rear left
  - {name: rotor4, mass: m_rotor, inertia: {ixx: Ixx_rotor, iyy: Iyy_rotor, izz: Izz_rotor}}   # rear right
joints:
  - {name: base, type: free, parent: world, child: fuselage}
  - name: hub1                  # front left: shaft inclined 12 deg to the left, clockwise seen from above
    type: universal
    parent: fuselage
    child: rotor1
    parent_point: hub1
    parent_rotation: [{axis: x, angle_deg: -12}]
    axes:
      - {axis: z, coordinate: azimuth, prescribed: {type: input_rate, rate: rotor_speed, initial: 0.0}}
      - {axis: x, coordinate: flap, spring: {stiffness: k_r, damping: c_r}}
  - name: hub2                  # front right: shaft inclined 12 deg to the right, counterclockwise seen from above
    type: universal
    parent: fuselage
    child: rotor2
    parent_point: hub2
    parent_rotation: [{axis: x, angle_deg: 12}]
    axes:
      - {axis: -z, coordinate: azimuth, prescribed: {type: input_rate, rate: rotor_speed, initial: 1.5707963267948966}}
      - {axis: x, coordinate: flap, spring: {stiffness: k_r, damping: c_r}}
  - name: hub3                  # rear left: shaft inclined 12 deg to the left, counterclockwise seen from above
    type: universal
    parent: fuselage
    child: rotor3
    parent_point: hub3
    parent_rotation: [{axis: x, angle_deg: -12}]
    axes:
      - {axis: -z, coordinate: azimuth, prescribed: {type: input_rate, rate: rotor_speed, initial: 1.5707963267948966}}
      - {axis: x, coordinate: flap, spring: {stiffness: k_r, damping: c_r}}
  - name: hub4                  # rear right: shaft inclined 12 deg to the right, clockwise seen from above
    type: universal
    parent: fuselage
    child: rotor4
    parent_point: hub4
    parent_rotation: [{axis: x, angle_deg: 12}]
    axes:
      - {axis: z, coordinate: azimuth, prescribed: {type: input_rate, rate: rotor_speed, initial: 0.0}}
      - {axis: x, coordinate: flap, spring: {stiffness: k_r, damping: c_r}}
loads:
  - type: rotor_blade
    name: rotor1a             # blade A of rotor 1, span along +y of the rotor
    body: rotor1
    root_point: [0, 0, 0]
    blade_rotation: [{axis: z, angle_deg: 90}]
    rotor: &rotor_cw
      {blades: 2, radius: 0.41, root_cutout: 0.15, chord: 0.05, twist: 0.0, rotation: 1,
       airfoil: {lift_slope: lift_slope, cd0: 0.015, cd2: 0.0}}
    rotor_speed: rotor_speed
    collective: theta_r1
    density: rho
    inflow: uniform
    radial_points: 4          # 4 Gauss points: exact to degree 7 in r; 8 points change the flight by 1.7e-6 rad/s
  - type: rotor_blade
    name: rotor1b             # blade B of rotor 1, span along -y of the rotor
    body: rotor1
    root_point: [0, 0, 0]
    blade_rotation: [{axis: z, angle_deg: -90}]
    rotor: *rotor_cw
    rotor_speed: rotor_speed
    collective: theta_r1
    density: rho
    inflow: uniform
    radial_points: 4          # 4 Gauss points: exact to degree 7 in r; 8 points change the flight by 1.7e-6 rad/s
  - type: rotor_blade
    name: rotor2a             # blade A of rotor 2, span along +y of the rotor
    body: rotor2
    root_point: [0, 0, 0]
    blade_rotation: [{axis: z, angle_deg: 90}]
    rotor: &rotor_ccw
      {blades: 2, radius: 0.41, root_cutout: 0.15, chord: 0.05, twist: 0.0, rotation: -1,
       airfoil: {lift_slope: lift_slope, cd0: 0.015, cd2: 0.0}}
    rotor_speed: rotor_speed
    collective: theta_r2
    density: rho
    inflow: uniform
    radial_points: 4          # 4 Gauss points: exact to degree 7 in r; 8 points change the flight by 1.7e-6 rad/s
  - type: rotor_blade
    name: rotor2b             # blade B of rotor 2, span along -y of the rotor
    body: rotor2
    root_point: [0, 0, 0]
    blade_rotation: [{axis: z, angle_deg: -90}]
    rotor: *rotor_ccw
    rotor_speed: rotor_speed
    collective: theta_r2
    density: rho
    inflow: uniform
    radial_points: 4          # 4 Gauss points: exact to degree 7 in r; 8 points change the flight by 1.7e-6 rad/s
  - type: rotor_blade
    name: rotor3a             # blade A of rotor 3, span along +y of the rotor
    body: rotor3
    root_point: [0, 0, 0]
    blade_rotation: [{axis: z, angle_deg: 90}]
    rotor: *rotor_ccw
    rotor_speed: rotor_speed
    collective: theta_r3
    density: rho
    inflow: uniform
    radial_points: 4          # 4 Gauss points: exact to degree 7 in r; 8 points change the flight by 1.7e-6 rad/s
  - type: rotor_blade
    name: rotor3b             # blade B of rotor 3, span along -y of the rotor
    body: rotor3
    root_point: [0, 0, 0]
    blade_rotation: [{axis: z, angle_deg: -90}]
    rotor: *rotor_ccw
    rotor_speed: rotor_speed
    collective: theta_r3
    density: rho
    inflow: uniform
    radial_points: 4          # 4 Gauss points: exact to degree 7 in r; 8 points change the flight by 1.7e-6 rad/s
  - type: rotor_blade
    name: rotor4a             # blade A of rotor 4, span along +y of the rotor
    body: rotor4
    root_point: [0, 0, 0]
    blade_rotation: [{axis: z, angle_deg: 90}]
    rotor: *rotor_cw
    rotor_speed: rotor_speed
    collective: theta_r4
    density: rho
    inflow: uniform
    radial_points: 4          # 4 Gauss points: exact to degree 7 in r; 8 points change the flight by 1.7e-6 rad/s
  - type: rotor_blade
    name: rotor4b             # blade B of rotor 4, span along -y of the rotor
    body: rotor4
    root_point: [0, 0, 0]
    blade_rotation: [{axis: z, angle_deg: -90}]
    rotor: *rotor_cw
    rotor_speed: rotor_speed
    collective: theta_r4
    density: rho
    inflow: uniform
    radial_points: 4          # 4 Gauss points: exact to degree 7 in r; 8 points change the flight by 1.7e-6 rad/s
simulation:
  duration: 2.0
  dt: 0.0002
  initial_state: {base.z: -10.0}
  plot: [base.wx, base.wy, base.wz, base.roll, base.pitch, base.yaw, hub1.flap, hub2.flap]
