# The simulated bench of config/sim.yaml's scenario (paper-bump's plant), with the road servo's
# drive stalling at t = 5 s: the plate stops, the command goes on - the supervisor's
# following-error check must latch FAULT within road_servo.following_error_s.
name: servo-stall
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
faults:
  - kind: servo_stall
    start: 5.0
    duration: 100.0
