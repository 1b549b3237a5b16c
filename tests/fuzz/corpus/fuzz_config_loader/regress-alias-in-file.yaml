gains: &a
  lambda: *a
