# An ISO 8608 class B random road at 5 m/s (seeded), on the bench-level sensors:
# the realistic case (quantised encoders, noisy AC-coupled accelerometer, 16-bit ADC).
name: iso-b
duration: 20.0
road:
  type: iso8608
  class: B
  speed: 5.0            # m/s
  seed: 7
  n_max: 1.0            # cycles/m: 5 Hz at 5 m/s, within the road servo's bandwidth
plant:
  cs: 150.0             # N s/m: a little friction, as a real bench has
sensors:
  level: bench
sim:
  plant_rate: 10000
control:
  rate: 1000
gains:
  lambda: 10
  eta: 20
  v1: 2
  v2: 2
  switching: sat
  phi: 0.1
