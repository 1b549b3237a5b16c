# The reference of the closed-loop VM test (vm_closed_loop): `suspd sim` runs this in-process,
# the same run the guest makes through comedi_test with config/vm-comedi-test.yaml and
# bench_emulator (whose plant and road are the defaults below: sim::PlantParams{} and
# BumpRoadParams{}). It is config/scenarios/paper-bump.yaml cut to the bump, at 200 Hz, with
# a wider boundary layer. Keep the two sides equal: closed_loop_check.py compares them.
name: vm-paper-bump
duration: 8.0           # s: the bump (3.5..6.5 s) and 1.5 s of its ringing; the dip is left out
road:
  type: bump
  scale: 0.2
  rough: true
plant:
  mass_amp: 16.6        # kg, ms(t) = 30 + 16.6 sin(t)
  mass_omega: 1.0       # rad/s
  d1_amp: 0.015         # m/s, Eq. (12)
  d1_freq: 0.5          # Hz
  cs: 0.0               # N s/m
sensors:
  level: ideal          # the emulator runs --sensors ideal
sim:
  plant_rate: 10000     # Hz, as the emulator's --plant-hz
control:
  rate: 200             # Hz: what the TCG guest holds (it fell behind at 500 Hz)
  controllers: [smc-ndob]
gains:
  lambda: 10
  eta: 20
  v1: 2
  v2: 2
  switching: sat
  # The boundary layer's loop gain is eta/phi = 200 1/s at the paper's phi = 0.1: at 200 Hz
  # that is 1 per tick, and the valve chatters (peak_acc 110 m/s^2, lift-off). At phi = 0.3
  # it is 0.33 per tick, and the compared metrics at 200 Hz equal those at 1 kHz within 1 %.
  phi: 0.3
estimator:              # the defaults, stated because the daemon config must state the same
  accel_noise: 0.05
  position_noise: 1.0e-5
