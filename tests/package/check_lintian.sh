#!/bin/sh
# check_lintian.sh DEB: lintian on the package. Prints every tag (E, W, I, P); fails on any
# error (E:) or when lintian itself fails. The warnings that stay are explained in
# tests/package/lintian-notes.txt.
set -eu
[ $# -eq 1 ] || { echo "usage: $0 DEB" >&2; exit 2; }
command -v lintian >/dev/null || { echo "lintian missing (tools/setup-debian.sh installs it)" >&2; exit 1; }
out=$(mktemp)
trap 'rm -f "$out"' EXIT
rc=0
lintian --display-info --pedantic --fail-on none "$1" > "$out" 2>&1 || rc=$?
cat "$out"
[ "$rc" -eq 0 ] || { echo "lintian failed (exit $rc)"; exit 1; }
if grep -q '^E: ' "$out"; then
  echo "lintian reports errors (E:)"
  exit 1
fi
echo "lintian: no errors ($(grep -c '^W: ' "$out" || true) warnings)"
