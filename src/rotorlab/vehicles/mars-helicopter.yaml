# Ingenuity-like coaxial helicopter in the Mars atmosphere: one rigid free body (rotors' inertia
# folded in), a counter-rotating rotor pair as a rotor_coaxial load (lower rotor in the contracted
# upper wake), a small fuselage drag. Frames: world NED; body x forward, y right, z down, origin
# at the centre of mass; both shafts along body z; the upper rotor turns about +z (clockwise seen
# from above), the lower about -z. Not JPL's data: every number is an estimate or derived from
# one (sources, derivations and the physics: docs/presets.md#mars-helicopter, docs/mars-helicopter.md).
name: mars-helicopter
description: >
  Ingenuity-like coaxial helicopter (1.8 kg, R = 0.605 m, two 2-bladed counter-rotating rotors
  0.1 m apart at 2537 rpm) in the NASA GRC Mars atmosphere with g = 3.71 m/s^2. Rigid blades
  (no flapping), momentum inflow per rotor and per wake zone of the lower rotor with Coleman's
  fore-aft gradient of the skewed wake, a
  low-Reynolds-number airfoil polar. Controls: upper and lower collective, cyclic shared by both
  rotors. Input defaults are the hover trim at 5 m.
environment: {preset: mars}
parameters:
  - {name: rotor_speed, value: 265.7, unit: rad/s,
     description: "Speed of both rotors Omega (2537 rpm; tip speed 160.7 m/s)"}
inputs:
  - {name: theta_upper, default: 0.17401, unit: rad, description: Upper rotor collective at 3/4 radius}
  - {name: theta_lower, default: 0.20176, unit: rad, description: Lower rotor collective at 3/4 radius}
  - {name: theta_1c, default: 0.0, unit: rad,
     description: "Cyclic theta_1c (cos psi) of both rotors, each in its own azimuth"}
  - {name: theta_1s, default: 0.0, unit: rad,
     description: "Cyclic theta_1s (sin psi) of both rotors, each in its own azimuth"}
bodies:
  - name: fuselage
    mass: 1.8
    # fuselage box, 4 legs, motors/swashplates, solar panel and the 4 blades (azimuth-averaged)
    # about the common centre of mass, 0.0367 m above the fuselage-box centre (docs/presets.md)
    inertia: {ixx: 0.0440, iyy: 0.0440, izz: 0.0409}
    points:
      upper_hub: [0, 0, -0.1833]
joints:
  - {name: base, type: free, parent: world, child: fuselage}
loads:
  - type: rotor_coaxial
    name: rotors
    body: fuselage
    hub_point: upper_hub
    spacing: 0.10
    # the upper wake at the lower rotor: an actuator-disc slipstream 0.10 m (ζ = 0.165) below the upper
    # rotor, r_c = (1 + ζ/√(ζ² + 1))^(−1/2) = 0.9272 (docs/rotors.md)
    wake_contraction: actuator_disc
    # each wake zone of the lower rotor with its own momentum balance (docs/mars-helicopter.md:
    # ideal single-stream-tube theory assumes uniform disc loading, which these blades do not have)
    lower_inflow: two_zone
    # the skewed wake's fore-aft gradient (Coleman): with rigid blades it sets the speed stability M_u
    # (docs/mars-helicopter.md#inflow-gradient-why-coleman)
    inflow_distribution: coleman
    rotor_speed: rotor_speed
    collective_upper: theta_upper
    collective_lower: theta_lower
    cyclic_cos: theta_1c
    cyclic_sin: theta_1s
    radial_points: 8
    azimuth_points: 12
    upper:
      name: upper
      blades: 2
      radius: 0.605
      root_cutout: 0.10
      chord: 0.13
      twist: -0.20
      rotation: 1
      airfoil: {lift_slope: 5.0, alpha_zero_lift: 0.0, cd0: 0.025, cd1: 0.0, cd2: 1.5}
    lower:
      name: lower
      blades: 2
      radius: 0.605
      root_cutout: 0.10
      chord: 0.13
      twist: -0.20
      rotation: -1
      airfoil: {lift_slope: 5.0, alpha_zero_lift: 0.0, cd0: 0.025, cd1: 0.0, cd2: 1.5}
  - type: fuselage_drag
    name: body_drag
    body: fuselage
    flat_plate_area: [0.03, 0.03, 0.03]
simulation:
  duration: 10.0
  dt: 0.01
  initial_state: {base.z: -5.0}
  plot: [base.z, base.vz, base.roll, base.pitch, base.yaw, base.x, base.y]
