#!/bin/sh
# check_unit_verify.sh DEB: `systemd-analyze verify --root=` on the packaged units (the daemon's,
# the web page's) and the card's device drop-in, in a temporary root holding the extracted package. --root makes systemd
# resolve units and ExecStart=/ExecStopPost= binaries inside that root, so /usr/bin/suspd must
# be the package's own. The root also gets what the package does not ship but the installed
# system has: the host's system units (multi-user.target, sysinit.target, ...) and /bin/kill
# (ExecReload=; procps). Any complaint fails the test.
set -eu
[ $# -eq 1 ] || { echo "usage: $0 DEB" >&2; exit 2; }
deb=$1
root=$(mktemp -d)
trap 'rm -rf "$root"' EXIT
mkdir -p "$root/lib/systemd/system" "$root/bin"
cp -a /lib/systemd/system/. "$root/lib/systemd/system/"
# Whatever the host has of suspd (a cmake --install) must not stand in for the package's.
rm -rf "$root/lib/systemd/system/suspd.service" "$root/lib/systemd/system/suspd.service.d" \
       "$root/lib/systemd/system/suspd-web.service" "$root/lib/systemd/system/suspd-web.service.d" \
       "$root/lib/systemd/system/dev-comedi0.device.d"
cp /bin/kill "$root/bin/kill"
dpkg-deb -x "$deb" "$root"
[ -x "$root/usr/bin/suspd" ] || { echo "the package has no /usr/bin/suspd"; exit 1; }

out=$(mktemp)
rc=0
systemd-analyze verify --root="$root" --man=no suspd.service suspd-web.service dev-comedi0.device > "$out" 2>&1 || rc=$?
cat "$out"
if [ "$rc" -ne 0 ] || [ -s "$out" ]; then
  rm -f "$out"
  echo "systemd-analyze verify: exit $rc, output above"
  exit 1
fi
rm -f "$out"
echo "systemd-analyze verify: suspd.service, suspd-web.service and dev-comedi0.device (with its drop-in) are clean"
