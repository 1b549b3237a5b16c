# The simulated bench of config/sim.yaml's scenario, with the road encoder frozen from
# t = 5 s: the plate moves on but its reading does not, as with a stalled drive seen from
# the card - the supervisor's following-error check must latch FAULT.
name: road-encoder-stuck
duration: 15.0
road:
  type: bump
  scale: 0.2
  rough: true
plant:
  mass_amp: 16.6
  mass_omega: 1.0
  d1_amp: 0.015
  d1_freq: 0.5
  cs: 0.0
sensors:
  level: bench
faults:
  - kind: stuck
    signal: road
    start: 5.0
    duration: 100.0
