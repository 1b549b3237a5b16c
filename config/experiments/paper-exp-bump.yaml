# Section 5.2.2 on the bench (Table 5): the bump road of Eq. (48) compressed to 0.01 m, the
# bench's working limit. The road servo plays it under passive, SMC and SMC-NDOB in turn; every
# segment starts and ends at the plate's rest position.
name: paper-exp-bump
road:                   # the scenario schema, in m from the plate's rest position
  type: bump
  scale: 0.1            # Eq. (48)'s 0.0999 m bump and dip at scale 1 -> 0.01 m (paper-bump: 0.2)
  # On, as in the simulation study (paper-bump): the paper compresses the bump's amplitude to
  # 0.01 m, and d(t) (0.002 sin 2 pi t + 0.002 sin 7.5 pi t) rides on it unscaled, so the
  # plate peaks at 0.0134 m and d(t)'s 3.75 Hz term asks it for 1.1 m/s^2 (the servo: 3).
  # Without d(t) the slow bump alone shakes the chassis by 0.02 g at most, and SMC and
  # SMC-NDOB come within 3 % of each other on every measure.
  rough: true
controllers: [passive, smc, smc-ndob]   # in this order, one segment each
duration: 15.0          # s measured per controller: the bump and dip fill 3.5-11.5 s, then 3.5 s flat
settle: 5.0             # s armed at rest before each segment's road starts
# ramp: 2.0             # s into and out of the road; absent: the channel map's road_servo.ramp
repetitions: 1          # how often the whole controller sequence runs
# gains_file: my-gains.yaml   # relative to this file; absent: the daemon's gains
