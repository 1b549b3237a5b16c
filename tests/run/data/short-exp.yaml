# A short experiment for the process tests: two controllers, 2 s measured each, on a gentle
# sine well inside the road servo's limits (sim.yaml's channel map), with its own gains.
name: short-exp
road:
  type: sine
  amplitude: 0.005      # m
  freq: 1.0             # Hz: 0.031 m/s and 0.20 m/s^2 at the peaks
controllers: [passive, smc-ndob]
duration: 2.0           # s measured per controller
settle: 0.5             # s at rest, armed, before each segment's road starts
ramp: 0.5               # s into and out of the road
repetitions: 1
gains_file: short-exp-gains.yaml   # beside this file
