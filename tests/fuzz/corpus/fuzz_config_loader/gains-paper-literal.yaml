# The paper's law read literally: sign switching. It chatters (MODEL.md §4).
lambda: 10
eta: 20
v1: 2
v2: 2
switching: sign
