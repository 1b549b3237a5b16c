# The closed-loop VM test (tests/vm, CTest vm_closed_loop): suspd's own Comedi backend on a
# comedi_test device under the PREEMPT_RT kernel in qemu. tests/vm/bench_emulator runs the
# plant in the guest and writes the sensor voltages to AO channels that comedi_test loops back
# to the AI channels read here; it reads the valve's AO back the same way. The in-process
# reference is tests/vm/vm-paper-bump.yaml: keep the model, gains, estimator and rate equal.
#
# Channel layout: chassis, wheel, road on AI 0-2, the accelerometer on AI 4, the valve on AO 3.
# (The valve belongs on AO 4 with the accelerometer on AI 3, but the config schema refuses AO
# channels above 3, the 6229's count, whatever the card: see config/src/daemon_config.cpp.)
# comedi_test has 8 single-ended AI: aref ground (differential pairs need AI n+8).
# The road servo stays disabled: bench_emulator writes its sensor signals to comedi_test's AO
# channels, AO 1 (the servo's channel on the bench) among them. This file does not extend
# bench.yaml, so it says so itself rather than rely on the default.
daq:
  backend: comedi
  device: /dev/comedi0
  board: comedi_test
  calibration_file: ""          # none exists for comedi_test: nominal conversion, with a warning
  lock_subdevices: false        # bench_emulator reads the valve's AO and writes the AI loopback
channels:
  chassis:
    type: analog
    channel: 0
    range: 0                    # +-10 V
    aref: ground
    m_per_volt: 0.01            # bench_emulator --m-per-volt 0.01: +-0.1 m full scale, 3 um/LSB
    offset: 0.0
  wheel:
    type: analog
    channel: 1
    range: 0
    aref: ground
    m_per_volt: 0.01
    offset: 0.0
  road:
    type: analog
    channel: 2
    range: 0
    aref: ground
    m_per_volt: 0.01
    offset: 0.0
  accel:
    channel: 4                  # bench_emulator --accel-ch 4
    range: 0
    aref: ground
    sensitivity: 0.10194        # V/(m/s^2): 1 V/g, bench_emulator --accel-v-per-g 1
  valve:
    channel: 3                  # bench_emulator --valve-ch 3
    range: 0                    # +-10 V
    v_min: 0.0
    v_max: 10.0
    bias: 5.0                   # V, u0 (the emulator's plant has u0 = 5 V)
    safe: 5.0                   # V, held on every exit path (the test reads it back)
    slew: 0.0
  road_servo:
    enabled: false              # see the header: AO 1 carries the emulated wheel position
  # The emulator holds its bench at rest until suspd has zeroed and armed, so few samples do.
  zero_samples: 20
loop:
  rate: 200                     # Hz: what the TCG guest holds; use the VM for correctness only
  priority: 80
  cpu: 1                        # the guest has CPUs 0 and 1
  controller: smc-ndob
model:                          # as design_model() of the reference scenario's plant
  ms0: 30.0
  ks: 26140.0
  Aas: 0.0047
  kin: 6.0e4
gains:                          # as tests/vm/vm-paper-bump.yaml (phi: see there)
  lambda: 10
  eta: 20
  v1: 2
  v2: 2
  switching: sat
  phi: 0.3
estimator:
  accel_noise: 0.05
  position_noise: 1.0e-5
supervisor:
  rattle_space: 0.04
  deflection_frac: 0.9
  acc_limit: 40.0               # m/s^2; the reference run peaks at 1.7
  position_limit: 0.1           # m, the +-10 V span at 0.01 m/V
  # The emulated ideal accelerometer has no noise: at rest its code is constant, legitimately,
  # while suspd waits armed for the emulator to start (well under a second): allow 10 s.
  stuck_s: 10                   # s (2000 ticks at 200 Hz)
  # TCG can stall the guest for tens of milliseconds under host load: tolerate 250 ms.
  max_consecutive_overruns: 50
  max_gap_s: 0.25               # s, the same 250 ms for a gap between two ticks
  max_saturated_s: 2.0          # s at a rail; the reference never saturates
socket:
  path: /tmp/suspd-vm.sock
  group: ""
recording:
  dir: /tmp
