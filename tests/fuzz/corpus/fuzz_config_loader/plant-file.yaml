# suspd identify
ms0: 40.1  # kg
cs: 299.5
tau_v: 0.0241
air:
  V0: 7.3e-4
