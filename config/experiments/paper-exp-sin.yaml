# Section 5.2.1 on the bench (Table 4): the sine road at 0.01 m and 0.5 Hz, the amplitude the
# paper chose for the bench's stroke (half of Eq. (47)'s 0.02 m). The road servo plays it under
# passive, SMC and SMC-NDOB in turn; every segment starts and ends at the plate's rest position.
name: paper-exp-sin
road:                   # the scenario schema, in m from the plate's rest position
  type: sine
  amplitude: 0.01       # m
  freq: 0.5             # Hz
controllers: [passive, smc, smc-ndob]   # in this order, one segment each
duration: 20.0          # s measured per controller: ten periods of the road
settle: 5.0             # s armed at rest before each segment's road starts
# ramp: 2.0             # s into and out of the road; absent: the channel map's road_servo.ramp
repetitions: 1          # how often the whole controller sequence runs
# gains_file: my-gains.yaml   # relative to this file; absent: the daemon's gains
