extends: bench.yaml
loop: &m
  x: *m
