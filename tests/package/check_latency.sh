#!/bin/sh
# check_latency.sh DEB: the packaged bench/latency.sh runs as installed (its tree under
# /usr/lib/suspd: build/daemon/suspd -> /usr/bin/suspd, config/sim.yaml), here from the
# extracted package, for 1 s. Skipped (77) without cyclictest, python3 or root (SCHED_FIFO).
set -eu
[ $# -eq 1 ] || { echo "usage: $0 DEB" >&2; exit 2; }
command -v cyclictest >/dev/null || { echo "skip: no cyclictest (rt-tests)"; exit 77; }
[ -x /usr/bin/python3 ] || { echo "skip: no /usr/bin/python3"; exit 77; }
[ "$(id -u)" -eq 0 ] || { echo "skip: not root"; exit 77; }
root=$(mktemp -d)
trap 'rm -rf "$root"' EXIT
dpkg-deb -x "$1" "$root"
out=$root/latency.out
# CPU 0: present on every machine (latency.sh pins both loops to CPU).
CPU=0 "$root/usr/lib/suspd/bench/latency.sh" 1 > "$out" 2>&1 || { cat "$out"; echo "latency.sh failed"; exit 1; }
cat "$out"
for row in suspd cyclictest ratio; do
  grep -q "^$row " "$out" || { echo "latency.sh printed no '$row' row"; exit 1; }
done
