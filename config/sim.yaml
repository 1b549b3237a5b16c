# The simulated bench: the same daemon and channel map as the bench (bench.yaml), the card
# replaced by the bench model. Only the differences are written here.
extends: bench.yaml
daq:
  backend: sim
socket:
  path: /tmp/suspd-sim.sock
  group: ""
recording:
  dir: /tmp
sim:
  scenario: paper-bump
  repeat: true
  # plant_file: bench-plant.yaml   # a plant identified from the bench (suspd identify --out),
  #                                # over the scenario's plant; relative to this file
supervisor:
  # A desktop or VM without PREEMPT_RT wakes a few ms late now and then; on the bench
  # (bench.yaml) a gap of 5 ms while armed is a FAULT, here 50 ms is.
  max_gap_s: 0.05
