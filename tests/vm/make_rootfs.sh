#!/bin/sh
# make_rootfs.sh CACHE_DIR
#
# Builds, once, the Debian root filesystem the system test boots with systemd as PID 1: a
# minimal bookworm (debootstrap --variant=minbase) with systemd, udev and the runtime
# libraries suspd's package depends on, so that `dpkg -i suspd.deb` works in a guest that has
# no network. Prints ROOTFS=/abs/path. The guest mounts it read-only (9p) under a tmpfs
# overlay, so one tree serves every run; a changed package list builds a new tree.
# About a minute with the download. Needs root (debootstrap); SUSPD_VM_MIRROR overrides the
# mirror.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
. "$here/lib.sh"

[ $# -eq 1 ] || { echo "usage: $0 CACHE_DIR" >&2; exit 2; }
mkdir -p "$1"
cache=$(cd "$1" && pwd)
suite=bookworm
mirror=${SUSPD_VM_MIRROR:-http://deb.debian.org/debian}
# systemd + udev: the system under test. The libraries: what suspd.deb's Depends resolve to
# (dpkg -i in the guest fails loudly, naming the package, if this list falls behind).
pkgs="systemd systemd-sysv udev kmod procps libcomedi0 libyaml-cpp0.7 libspdlog1.10 libfmt9 libmatio11 zlib1g libnlopt-cxx0 libcpp-httplib0.11"

vm_need_pkgs debootstrap
key=$(printf '%s %s %s\n' "$suite" "$mirror" "$pkgs" | cksum | cut -d' ' -f1)
root="$cache/rootfs-$suite-$key"

exec 9>"$cache/.rootfs.lock"
flock 9
if [ -f "$root/.complete" ]; then
    echo "ROOTFS=$root"
    exit 0
fi
vm_log "debootstrap $suite into $root (once)"
vm_as_root rm -rf "$root.tmp"
include=$(printf '%s' "$pkgs" | tr ' ' ',')
vm_as_root debootstrap --variant=minbase --include="$include" "$suite" "$root.tmp" "$mirror" \
    >"$cache/rootfs-$key.log" 2>&1 || { tail -n 20 "$cache/rootfs-$key.log" >&2; vm_die "debootstrap failed"; }
# The downloaded .debs are not needed in the guest.
vm_as_root rm -rf "$root.tmp/var/cache/apt/archives/"*.deb
vm_as_root touch "$root.tmp/.complete"
vm_as_root rm -rf "$root"
vm_as_root mv "$root.tmp" "$root"
echo "ROOTFS=$root"
