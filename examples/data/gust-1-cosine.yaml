# A 1-cosine gust for `rotorlab simulate --wind`: peak (3, 3, 0) m/s in W (NED: towards north-east),
# from t = 1 s to 3 s. The `steps` wind with 1-cosine ramps of 1 s: up to the peak from 1 s to 2 s,
# back down from 2 s to 3 s, together v = v_g/2 (1 - cos(2 pi (t - 1 s)/2 s)). Same as
# rotorlab.sim.scenarios.one_minus_cosine_gust((3, 3, 0), start=1.0, length=2.0).
wind:
  type: steps
  initial: [0.0, 0.0, 0.0]
  ramp_time: 1.0
  steps:
    - {time: 1.0, velocity: [3.0, 3.0, 0.0]}
    - {time: 2.0, velocity: [0.0, 0.0, 0.0]}
