# paper-bump on the simulated bench, and at t = 1.0 s the loop thread dies of SIGSEGV
# inside the DAQ read (sim fault `crash`): the fatal-signal handler must leave the valve safe.
name: crash
duration: 15.0
road:
  type: bump
  scale: 0.2
faults:
  - kind: crash
    start: 1.0
    duration: 1.0
