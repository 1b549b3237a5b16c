#!/bin/sh
# build_deb.sh CPACK CPACK_CONFIG OUT_DIR: builds the Debian package with CPack from an
# already built tree into OUT_DIR/cpack and leaves it at the fixed path OUT_DIR/suspd.deb,
# which the other package tests and the VM system test use (fixture suspd_deb).
set -eu
[ $# -eq 3 ] || { echo "usage: $0 CPACK CPACK_CONFIG OUT_DIR" >&2; exit 2; }
cpack=$1 config=$2 out=$3
mkdir -p "$out"
rm -rf "$out/cpack"
"$cpack" --config "$config" -G DEB -B "$out/cpack"
set -- "$out"/cpack/suspd_*.deb
if [ $# -ne 1 ] || [ ! -f "$1" ]; then
  echo "build_deb: expected one suspd_*.deb in $out/cpack, found: $*" >&2
  exit 1
fi
# Atomically, so a reader never sees half a file.
cp "$1" "$out/suspd.deb.tmp"
mv -f "$out/suspd.deb.tmp" "$out/suspd.deb"
dpkg-deb --info "$out/suspd.deb"
echo "build_deb: $out/suspd.deb ($(basename "$1"))"
