#!/usr/bin/env bash
# check_contents.sh DEB SOURCE_DIR VERSION: the package's files (paths, modes, owners, the
# content of the systemd/udev/config files), its conffiles, maintainer scripts and control
# fields, against the source tree. Prints every failed check; exit 1 if any failed.
set -euo pipefail
[ $# -eq 3 ] || { echo "usage: $0 DEB SOURCE_DIR VERSION" >&2; exit 2; }
deb=$1 src=$2 version=$3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }

dpkg-deb -x "$deb" "$tmp/root"
dpkg-deb -e "$deb" "$tmp/ctrl"
root=$tmp/root

# --- files: exactly these (directories aside), with these modes and owners -----------------
{
  echo "-rwxr-xr-x ./usr/bin/suspd"
  echo "-rwxr-xr-x ./usr/bin/suspctl"
  echo "-rw-r--r-- ./etc/suspd/bench.yaml"
  echo "-rw-r--r-- ./etc/suspd/sim.yaml"
  for f in "$src"/config/gains/*.yaml; do echo "-rw-r--r-- ./etc/suspd/gains/${f##*/}"; done
  for f in "$src"/config/scenarios/*; do echo "-rw-r--r-- ./usr/share/suspd/scenarios/${f##*/}"; done
  for f in "$src"/config/experiments/*; do echo "-rw-r--r-- ./usr/share/suspd/experiments/${f##*/}"; done
  echo "-rw-r--r-- ./usr/share/suspd/report_figure.py"
  echo "-rw-r--r-- ./lib/systemd/system/suspd.service"
  echo "-rw-r--r-- ./lib/systemd/system/suspd-web.service"
  echo "-rw-r--r-- ./lib/systemd/system/dev-comedi0.device.d/suspd.conf"
  echo "-rw-r--r-- ./lib/udev/rules.d/90-suspd-comedi.rules"
  echo "-rw-r--r-- ./usr/lib/sysusers.d/suspd.conf"
  echo "-rw-r--r-- ./usr/lib/tmpfiles.d/suspd.conf"
  echo "-rwxr-xr-x ./usr/lib/suspd/bench/latency.sh"
  echo "-rw-r--r-- ./usr/lib/suspd/config/bench.yaml"
  echo "-rw-r--r-- ./usr/lib/suspd/config/sim.yaml"
  for f in "$src"/config/gains/*.yaml; do echo "-rw-r--r-- ./usr/lib/suspd/config/gains/${f##*/}"; done
  echo "lrwxrwxrwx ./usr/lib/suspd/build/daemon/suspd -> ../../../../bin/suspd"
  echo "-rw-r--r-- ./usr/share/doc/suspd/README.md"
  echo "-rw-r--r-- ./usr/share/doc/suspd/copyright"
  echo "-rw-r--r-- ./usr/share/doc/suspd/changelog.Debian.gz"
  echo "-rw-r--r-- ./usr/share/doc/suspd/docs/paper-bump.png"
  for f in "$src"/systemd/examples/*.conf; do echo "-rw-r--r-- ./usr/share/doc/suspd/examples/${f##*/}"; done
} | sort > "$tmp/expected"
# dpkg-deb -c: MODE OWNER SIZE DATE TIME PATH [-> TARGET]
dpkg-deb -c "$deb" > "$tmp/listing"
awk '$1 !~ /^d/ { line = $1; for (i = 6; i <= NF; i++) line = line " " $i; print line }' \
  "$tmp/listing" | sort > "$tmp/actual"
if ! diff -u "$tmp/expected" "$tmp/actual" > "$tmp/files.diff"; then
  fail "file list differs (- expected, + in the package):"; cat "$tmp/files.diff"
fi
awk '$2 != "root/root" { print }' "$tmp/listing" > "$tmp/owners"
[ ! -s "$tmp/owners" ] || { fail "entries not owned by root/root:"; cat "$tmp/owners"; }

# Shipped verbatim from the source tree.
same() { cmp -s "$src/$1" "$root/$2" || fail "$2 differs from $1"; }
same systemd/suspd.service lib/systemd/system/suspd.service
same systemd/suspd-web.service lib/systemd/system/suspd-web.service
same systemd/device-timeout.conf lib/systemd/system/dev-comedi0.device.d/suspd.conf
same systemd/90-suspd-comedi.rules lib/udev/rules.d/90-suspd-comedi.rules
same systemd/suspd.sysusers usr/lib/sysusers.d/suspd.conf
same systemd/suspd.tmpfiles usr/lib/tmpfiles.d/suspd.conf
same config/bench.yaml etc/suspd/bench.yaml
same config/sim.yaml etc/suspd/sim.yaml
same config/bench.yaml usr/lib/suspd/config/bench.yaml
same config/sim.yaml usr/lib/suspd/config/sim.yaml
same bench/latency.sh usr/lib/suspd/bench/latency.sh
same sim/report_figure.py usr/share/suspd/report_figure.py
same README.md usr/share/doc/suspd/README.md
same systemd/debian/copyright usr/share/doc/suspd/copyright
[ -x "$root/usr/lib/suspd/build/daemon/suspd" ] || fail "usr/lib/suspd/build/daemon/suspd does not resolve to the binary"

# The udev rule: group iocard, tagged for systemd, matching the card and its subdevice nodes.
rule=$(grep -v '^[[:space:]]*#' "$root/lib/udev/rules.d/90-suspd-comedi.rules")
grep -q 'GROUP="iocard"' <<< "$rule" || fail "udev rule: no GROUP=\"iocard\""
grep -q 'MODE="0660"' <<< "$rule" || fail "udev rule: no MODE=\"0660\""
grep -q 'TAG+="systemd"' <<< "$rule" || fail "udev rule: not tagged for systemd"
glob=$(sed -n 's/.*KERNEL=="\([^"]*\)".*/\1/p' <<< "$rule")
for node in comedi0 comedi1 comedi0_subd2; do
  # shellcheck disable=SC2254  # the rule's glob, matched as udev (fnmatch) would
  case $node in $glob) ;; *) fail "udev rule KERNEL==\"$glob\" does not match $node" ;; esac
done
bare=comedi
# shellcheck disable=SC2254
case $bare in $glob) fail "udev rule KERNEL==\"$glob\" matches a bare 'comedi'" ;; esac

# sysusers/tmpfiles: the identities the unit names.
grep -Eq '^u suspd .*/var/lib/suspd$' "$root/usr/lib/sysusers.d/suspd.conf" || fail "sysusers: no user suspd with home /var/lib/suspd"
grep -Eq '^g iocard ' "$root/usr/lib/sysusers.d/suspd.conf" || fail "sysusers: no group iocard"
for d in /var/lib/suspd /var/lib/suspd/recordings; do
  grep -Eq "^d $d 0750 suspd suspd" "$root/usr/lib/tmpfiles.d/suspd.conf" || fail "tmpfiles: no '$d 0750 suspd suspd'"
done

# Built for the /usr prefix: its compiled-in fallback for the installed scenarios.
LC_ALL=C grep -aq '/usr/share/suspd' "$root/usr/bin/suspd" || fail "usr/bin/suspd was not built for the /usr prefix (no /usr/share/suspd in it)"
if LC_ALL=C grep -aq '/usr/local/share/suspd' "$root/usr/bin/suspd"; then fail "usr/bin/suspd was built for /usr/local"; fi

# Debian's documentation files.
head -n 1 "$root/usr/share/doc/suspd/copyright" | grep -qx 'Format: https://www.debian.org/doc/packaging-manuals/copyright-format/1.0/' \
  || fail "copyright is not in the machine-readable format"
gz=$root/usr/share/doc/suspd/changelog.Debian.gz
gzip -t "$gz" || fail "changelog.Debian.gz is not a valid gzip file"
# gzip -n: no file name (FLG bit 3) and a zero MTIME in the header.
read -r -a hdr <<< "$(od -An -tu1 -N8 "$gz")"
{ [ $((hdr[3] & 8)) -eq 0 ] && [ "${hdr[4]}${hdr[5]}${hdr[6]}${hdr[7]}" = 0000 ]; } \
  || fail "changelog.Debian.gz has a name or time stamp (not gzip -n)"
top=$(zcat "$gz" | head -n 1)
[[ $top == "suspd ($version-1) "* ]] || fail "changelog's latest entry is '$top', not suspd ($version-1)"

# --- control -------------------------------------------------------------------------------
field() { dpkg-deb -f "$deb" "$1"; }
[ "$(field Package)" = suspd ] || fail "Package: $(field Package)"
[ "$(field Version)" = "$version-1" ] || fail "Version: $(field Version), expected $version-1"
[ "$(field Architecture)" = "$(dpkg --print-architecture)" ] || fail "Architecture: $(field Architecture)"
[[ $(field Maintainer) =~ ^[^\<]+\ \<[^@\>]+@[^\>]+\>$ ]] || fail "Maintainer: '$(field Maintainer)'"
[[ $(field Section) =~ ^(science|misc)$ ]] || fail "Section: $(field Section)"
[ "$(field Priority)" = optional ] || fail "Priority: $(field Priority)"
[ -n "$(field Installed-Size)" ] || fail "no Installed-Size"
desc=$(field Description)
[ "$(printf '%s\n' "$desc" | wc -l)" -ge 3 ] || fail "Description has no extended part"
depends=$(field Depends)
echo "Depends: $depends"
# The package names alone (no version constraints), one a line.
names=$(tr ',|' '\n' <<< "$depends" | sed 's/^ *//; s/[ (].*//')
for p in libc6 libstdc++6 libcomedi0 libyaml-cpp libspdlog libfmt libcpp-httplib systemd udev procps; do
  # the name itself, or with its soname version (libyaml-cpp0.7, libspdlog1.10-fmt9)
  found=0
  while read -r n; do [[ $n =~ ^"$p"([0-9].*)?$ ]] && found=1; done <<< "$names"
  [ "$found" = 1 ] || fail "Depends lacks $p: $depends"
done

for s in postinst prerm postrm; do
  f=$tmp/ctrl/$s
  if [ ! -f "$f" ]; then fail "no $s"; continue; fi
  [ "$(stat -c %a "$f")" = 755 ] || fail "$s has mode $(stat -c %a "$f"), not 755"
  cmp -s "$f" "$src/systemd/debian/$s" || fail "$s differs from systemd/debian/$s"
  sh -n "$f" || fail "$s: syntax error"
  head -n 1 "$f" | grep -qx '#!/bin/sh' || fail "$s is not a POSIX sh script"
done
# conffiles: exactly the files under /etc.
[ "$(stat -c %a "$tmp/ctrl/conffiles")" = 644 ] || fail "conffiles has mode $(stat -c %a "$tmp/ctrl/conffiles")"
(cd "$root" && find etc -type f -printf '/%p\n' | sort) > "$tmp/etc_files"
sort "$tmp/ctrl/conffiles" > "$tmp/conffiles"
if ! diff -u "$tmp/etc_files" "$tmp/conffiles" > "$tmp/conffiles.diff"; then
  fail "conffiles are not exactly the files under /etc (- files, + conffiles):"; cat "$tmp/conffiles.diff"
fi
# md5sums cover every file (dpkg --verify needs them).
(cd "$root" && md5sum -c --quiet "$tmp/ctrl/md5sums") || fail "md5sums do not match the files"

echo "conffiles:"; sed 's/^/  /' "$tmp/ctrl/conffiles"
if [ "$fails" -ne 0 ]; then
  echo "$fails check(s) failed"
  exit 1
fi
echo "package contents: all checks passed"
