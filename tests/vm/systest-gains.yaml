# /etc/suspd/gains/systest.yaml of the system test: the paper's gains, phi as the VM tests.
lambda: 10
eta: 20
v1: 2
v2: 2
switching: sat
phi: 0.3
