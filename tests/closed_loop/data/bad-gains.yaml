# eta must be > 0
lambda: 10
eta: 0
