# The simulated bench: the same daemon and channel map as the bench (bench.yaml), the road
# servo included, the card replaced by the bench model. Only the differences are written here.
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
  road: servo                   # servo: the plate follows the road servo, as on the bench (at rest
                                # unless an experiment plays); scenario: the scenario's road plays
                                # by itself (no road servo, no experiments)
  # plant_file: bench-plant.yaml   # a plant identified from the bench (suspd identify --out),
  #                                # over the scenario's plant; relative to this file
  servo:                        # the road plate's drive (bench.yaml's road_servo): a second-order
                                # lag from the commanded to the actual plate position
    bandwidth_hz: 10.0          # Hz, natural frequency of the drive's position loop
    damping: 0.7                # damping ratio (zeta)
supervisor:
  # A desktop or VM without PREEMPT_RT wakes a few ms late now and then; on the bench
  # (bench.yaml) a gap of 5 ms while armed is a FAULT, here 50 ms is.
  max_gap_s: 0.05
