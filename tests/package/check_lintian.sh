#!/bin/sh
# check_lintian.sh DEB: lintian on the package. Prints every tag (E, W, I, P); fails on any
# error (E:) or when lintian itself fails. What bookworm's lintian says and why it stays:
#   W initial-upload-closes-no-bugs: the package is not in Debian's archive, so no ITP bug.
#   W no-manual-page (suspd, suspctl): the README and --help are the documentation.
#   I binary-has-unneeded-section .comment: CPack's strip keeps the compiler's version note.
#   I hardening-no-fortify-functions: the build does not use dpkg-buildflags'
#     -D_FORTIFY_SOURCE=2 (it links with -z now and RELRO, so hardening-no-bindnow is gone).
#   I spelling-error-in-binary directtory: the source says "names a directory, not a file";
#     GCC writes that literal with overlapping immediate stores, and lintian reads the bytes.
#   I package-supports-alternative-init-but-no-init.d-script: systemd only, by design
#     (Type=notify, the watchdog and ExecStopPost= safe-output have no sysvinit equivalent).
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
