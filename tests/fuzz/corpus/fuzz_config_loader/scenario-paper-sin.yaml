# Section 4.2.1: the sine road of Eq. (47), 0.02 m at 0.5 Hz,
# with the time-varying mass and the mismatched disturbance d1.
name: paper-sin
duration: 15.0          # s
road:
  type: sine
  amplitude: 0.02      # m
  freq: 0.5            # Hz
plant:                  # Table 1 is the default; these restate the paper's Section 4.1
  mass_amp: 16.6        # kg, ms(t) = 30 + 16.6 sin(t)
  mass_omega: 1.0       # rad/s
  d1_amp: 0.015         # m/s, Eq. (12)
  d1_freq: 0.5          # Hz
  cs: 0.0               # N s/m: the paper's bench has no damper
sensors:
  level: ideal          # ideal | bench | stress
sim:
  plant_rate: 10000     # Hz, RK4 step
control:
  rate: 1000            # Hz
  controllers: [passive, smc, smc-ndob]
gains:                  # Section 4.1, with the boundary layer of MODEL.md §4
  lambda: 10
  eta: 20
  v1: 2
  v2: 2
  switching: sat
  phi: 0.1
