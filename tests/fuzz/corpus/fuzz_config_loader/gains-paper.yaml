# The paper's gains (Section 4.1) with the boundary layer (MODEL.md §4).
lambda: 10      # 1/s
eta: 20         # m/s^2
v1: 2           # 1/s
v2: 2           # 1/s
switching: sat  # sat | sign
phi: 0.1        # m/s
