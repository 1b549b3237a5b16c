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
