# Every experiment key: a random road, repeated and duplicated controllers, a gains file.
name: every-key
road:
  type: iso8608
  class: B
  speed: 10
  seed: 3
controllers: [smc-ndob, passive, smc-ndob]
duration: 12.5
settle: 1
ramp: 0.5
repetitions: 2
gains_file: gains/paper.yaml
