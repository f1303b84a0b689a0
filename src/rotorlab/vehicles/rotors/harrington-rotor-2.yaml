# Harrington rotor 2 (NACA TN-2318, 1951), single rotor with its coaxial partner.
# Geometry from the digitized data's header: R = 3.81 m, 2 blades, constant chord
# c = σπR/N_b = 0.4548 m for σ = 0.076, untwisted NACA 0012, root cut-out r/R = 0.2,
# rotor spacing z/R = 0.16. Airfoil polar: rotorlab's default NACA-0012-like polar
# (a = 5.73/rad, cd = 0.011 + 1.0 α²), an estimate (see docs/rotors.md).
name: harrington-rotor-2
description: Harrington (1951) rotor 2, 2 blades, R = 3.81 m, sigma = 0.076, untwisted NACA 0012
rotor:
  name: upper
  blades: 2
  radius: 3.81
  root_cutout: 0.2
  chord: 0.4548
  twist: 0.0
  airfoil: {lift_slope: 5.73, cd0: 0.011, cd1: 0.0, cd2: 1.0}
coaxial:
  spacing: 0.16
  wake_contraction: actuator_disc   # r_c = (1 + ζ/√(ζ² + 1))^(−1/2) = 0.9293 at ζ = 0.16 (docs/rotors.md)
  lower:
    name: lower
    blades: 2
    radius: 3.81
    root_cutout: 0.2
    chord: 0.4548
    twist: 0.0
    rotation: -1
    airfoil: {lift_slope: 5.73, cd0: 0.011, cd1: 0.0, cd2: 1.0}
rotor_speed_rpm: 275.0     # tip speed 109.7 m/s (327-392 ft/s tested)
density: 1.225
