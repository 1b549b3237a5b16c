# The bench: NI PCI-6229 through Comedi (ni_pcimio). Every key has a default (see README).
daq:
  backend: comedi
  device: /dev/comedi0
  board: pci-6229
  calibration_file: ""          # "": comedilib's default (comedi_soft_calibrate writes it)
channels:
  chassis:                      # cable encoder, X4 quadrature on counter 0
    type: counter
    counter: 0
    pfi_a: 8
    pfi_b: 10
    pfi_z: -1                   # no index
    m_per_count: 1.0e-5         # m/count (0.01 mm)
    direction: 1
  wheel:                        # cable encoder on counter 1
    type: counter
    counter: 1
    pfi_a: 3
    pfi_b: 11
    pfi_z: -1
    m_per_count: 1.0e-5
    direction: 1
  road:                         # the 6229 has two counters: the road encoder comes in as a voltage
    type: analog
    channel: 0
    range: 0                    # +-10 V
    aref: diff
    m_per_volt: 0.01
    offset: 0.0
  accel:                        # PCB 352C03 through its conditioner, 1 V/g
    channel: 1
    range: 0
    aref: diff
    sensitivity: 0.10194        # V/(m/s^2)
  valve:                        # proportional pressure regulator, 0-10 V on AO 0
    channel: 0
    v_min: 0.0
    v_max: 10.0
    bias: 5.0                   # V, u0: 3 bar at equilibrium
    safe: 5.0                   # V, held on every exit path (the passive state)
    slew: 0.0                   # V/s, 0 for none
  road_servo:                   # the road plate's servo drive on AO 1 (the paper's Section 5); it
                                # closes its own position loop, +-10 V over its stroke. Moved only
                                # by an experiment; the values are set from the drive's parameters.
    enabled: true
    channel: 1
    range: 0                    # +-10 V
    volts_per_m: 100.0          # V/m of commanded position (the drive's input scale)
    offset: 0.0                 # V at the plate's rest position
    stroke: 0.04                # m, |command| never exceeds it: 4 V at 100 V/m
    max_velocity: 0.2           # m/s
    max_acceleration: 3.0       # m/s^2
    ramp: 2.0                   # s, from rest into a road profile and back out
    max_following_error: 0.005  # m, the road encoder this far from the command ...
    following_error_s: 0.1      # s, ... this long is a FAULT (a stalled or unpowered drive)
    lag_s: 0.025                # s, the drive's lag behind a moving command (2 zeta/wn): allowed on top
  zero_samples: 500
loop:
  rate: 1000                    # Hz
  priority: 80                  # SCHED_FIFO; at most the unit's LimitRTPRIO= (80)
  cpu: 1
  controller: smc-ndob
model:                          # the design model of Eqs. (16)-(18)
  ms0: 30.0
  ks: 26140.0
  Aas: 0.0047
  kin: 6.0e4
gains_file: gains/paper.yaml
estimator:
  accel_noise: 0.05
  position_noise: 1.0e-5
supervisor:                     # every duration in seconds: the same at any loop rate
  rattle_space: 0.04
  deflection_frac: 0.9
  acc_limit: 40.0
  max_gap_s: 0.005              # a gap this long between two ticks while armed: FAULT (stall)
  stuck_s: 0.5                  # the accelerometer's code unchanged this long while armed
  max_saturated_s: 2.0          # the valve at a rail this long while armed
socket:
  path: /run/suspd/control.sock   # the unit's RuntimeDirectory=suspd
  group: suspd                    # operators join group suspd; the daemon must be a member
recording:
  dir: /var/lib/suspd/recordings  # the unit's StateDirectory=; `record start NAME` stays in it
metrics:                        # the comfort figures `suspd report` gives for a recording
  weighting: iso2631-wk         # ISO 2631-1 Annex A Wk (vertical, seated; needs >= 500 Hz recordings);
                                # iso2631-wd (horizontal), or paper-eq46 (the paper's Eq. (46), as `suspd sim`)
web:                            # `suspd web` (suspd-web.service): the live scope and gain panel in a browser
  listen: 127.0.0.1:8080        # HOST:PORT; "" turns the page off. Off this machine (a LAN address, 0.0.0.0,
                                # "[::]:8080") it needs token_file too
  token_file: ""                # a file holding the page's secret (>= 16 characters, chmod 600); open
                                # the page as http://HOST:PORT/?token=SECRET
