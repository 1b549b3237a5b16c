# A short experiment for the tests: the paper's experimental sine (0.01 m, 0.5 Hz), two
# controllers, 4 s measured each, 1 s settle, 1 s ramps.
name: short-sine
road:
  type: sine
  amplitude: 0.01
  freq: 0.5
controllers: [passive, smc-ndob]
duration: 4.0
settle: 1.0
ramp: 1.0
repetitions: 1
