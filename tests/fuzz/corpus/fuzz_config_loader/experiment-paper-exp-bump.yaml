# Section 5.2.2 on the bench (Table 5): the bump road of Eq. (48) compressed to 0.01 m, the
# bench's working limit. The road servo plays it under passive, SMC and SMC-NDOB in turn; every
# segment starts and ends at the plate's rest position.
name: paper-exp-bump
road:                   # the scenario schema, in m from the plate's rest position
  type: bump
  scale: 0.1            # Eq. (48)'s 0.0999 m bump and dip at scale 1 -> 0.01 m (paper-bump: 0.2)
  # Off: Eq. (48)'s roughness d(t) (two 0.002 m sines) is not scaled, so with it the peak
  # would be 0.0134 m, not the paper's 0.01 m, and its 3.75 Hz term would ask the plate for
  # 1.1 m/s^2, forty times the bump's. Table 5's passive peak x1, 0.0098 m, fits 0.01 m.
  rough: false
controllers: [passive, smc, smc-ndob]   # in this order, one segment each
duration: 15.0          # s measured per controller: the bump and dip fill 3.5-11.5 s, then 3.5 s flat
settle: 5.0             # s armed at rest before each segment's road starts
# ramp: 2.0             # s into and out of the road; absent: the channel map's road_servo.ramp
repetitions: 1          # how often the whole controller sequence runs
# gains_file: my-gains.yaml   # relative to this file; absent: the daemon's gains
