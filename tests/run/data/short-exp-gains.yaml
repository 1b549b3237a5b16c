# The gains short-exp.yaml runs with: a lambda the daemon's config does not have, so the
# test can see that the experiment's gains_file took effect.
lambda: 11
