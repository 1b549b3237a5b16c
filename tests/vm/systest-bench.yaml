# /etc/suspd/bench.yaml of the system test (systest_guest.sh installs it over the package's):
# the comedi_test device of the other VM tests, with the package's paths, socket and gains.
# Channels: the position sensors on AI 0-2, the accelerometer on AI 4, the valve on AO 3, as
# config/vm-comedi-test.yaml; nothing writes AO 0-2 and 4 here, so the sensors read a steady
# 0 V and an armed controller outputs exactly its bias.
daq:
  backend: comedi
  device: /dev/comedi0
  board: comedi_test
  calibration_file: ""          # none exists for comedi_test: nominal conversion, with a warning
  lock_subdevices: false        # the test reads the valve back (AI 3) while suspd runs
channels:
  chassis: {type: analog, channel: 0, range: 0, aref: ground, m_per_volt: 0.01, offset: 0.0}
  wheel: {type: analog, channel: 1, range: 0, aref: ground, m_per_volt: 0.01, offset: 0.0}
  road: {type: analog, channel: 2, range: 0, aref: ground, m_per_volt: 0.01, offset: 0.0}
  accel: {channel: 4, range: 0, aref: ground, sensitivity: 0.10194}
  valve:
    channel: 3
    range: 0                    # +-10 V
    v_min: 0.0
    v_max: 10.0
    bias: 5.0                   # V: what the armed controller drives at rest
    safe: 2.0                   # V: not the bias, so the read-back tells armed from safe
    slew: 0.0
  zero_samples: 20
loop:
  rate: 100                     # Hz: the system test is about systemd, not timing
  priority: 80                  # = the unit's LimitRTPRIO
  cpu: 1
  controller: smc-ndob
model: {ms0: 30.0, ks: 26140.0, Aas: 0.0047, kin: 6.0e4}
gains_file: gains/systest.yaml
estimator: {accel_noise: 0.05, position_noise: 1.0e-5}
supervisor:
  rattle_space: 0.04
  deflection_frac: 0.9
  acc_limit: 40.0
  position_limit: 0.1
  stuck_s: 0                    # off: comedi_test's undriven inputs are steady by design
  max_consecutive_overruns: 1000  # TCG (and a busy host) stall the guest now and then
  max_gap_s: 1.0
  max_saturated_s: 2.0
socket:
  path: /run/suspd/control.sock
  group: suspd
recording:
  dir: /var/lib/suspd/recordings
