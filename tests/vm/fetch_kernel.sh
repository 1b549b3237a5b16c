#!/bin/sh
# fetch_kernel.sh CACHE_DIR
#
# Downloads Debian's PREEMPT_RT kernel once and extracts what the VM tests need (the vmlinuz
# and drivers/comedi/*.ko) under CACHE_DIR. Prints, on stdout, shell-style lines:
#   VMLINUZ=/abs/path/boot/vmlinuz-VER
#   MODULES=/abs/path/lib/modules/VER
#   KVER=VER
# A second run with the same package resolved reuses the cache and downloads nothing.
# The versioned package is resolved through the metapackage, because security updates rename it.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
. "$here/lib.sh"

[ $# -eq 1 ] || { echo "usage: $0 CACHE_DIR" >&2; exit 2; }
mkdir -p "$1"
cache=$(cd "$1" && pwd)
meta=linux-image-rt-amd64
# What an extracted tree holds; a tree extracted with another list is extracted again.
# 2: the comedi drivers, and virtio, 9p and overlay for the system test's shared root.
layout=2
complete() { [ "$(cat "$1/.complete" 2>/dev/null)" = "$layout" ]; }

# apt (apt-cache, apt-get download) and dpkg-deb are part of every Debian base system.
command -v apt-cache >/dev/null || vm_die "apt-cache not found: this script needs Debian"

# Two test runs may share the cache: one extracts, the other waits.
exec 9>"$cache/.lock"
flock 9

resolve() {
    apt-cache depends "$meta" 2>/dev/null \
        | awk '/Depends: linux-image-[0-9]/ { print $2; exit }'
}

# Prints the result lines for an extracted tree and exits.
report() {
    tree=$1
    vmlinuz=$(ls "$tree"/boot/vmlinuz-* 2>/dev/null | head -n 1)
    [ -n "$vmlinuz" ] || vm_die "no vmlinuz in $tree"
    kver=${vmlinuz##*/vmlinuz-}
    moddir=""
    for d in "$tree/lib/modules/$kver" "$tree/usr/lib/modules/$kver"; do
        [ -d "$d" ] && moddir=$d && break
    done
    [ -n "$moddir" ] || vm_die "no module directory for $kver in $tree"
    echo "VMLINUZ=$vmlinuz"
    echo "MODULES=$moddir"
    echo "KVER=$kver"
    exit 0
}

# Without the archive (offline, or lists naming a version it no longer holds), fall back on
# the kernel extracted last time, if any.
use_cached_or_die() {
    if [ -f "$cache/current" ] && complete "$cache/$(cat "$cache/current")"; then
        vm_log "$1; using the cached $(cat "$cache/current")"
        report "$cache/$(cat "$cache/current")"
    fi
    vm_die "$1"
}
update_lists() {
    vm_as_root env DEBIAN_FRONTEND=noninteractive apt-get update -qq || use_cached_or_die "apt-get update failed"
}

kpkg=$(resolve || true)
if [ -z "$kpkg" ]; then
    # No package lists (a fresh machine): update them, unless a cached tree already serves.
    if [ -f "$cache/current" ] && complete "$cache/$(cat "$cache/current")"; then
        use_cached_or_die "cannot resolve $meta"
    fi
    vm_log "resolving $meta: updating the package lists"
    update_lists
    kpkg=$(resolve || true)
    [ -n "$kpkg" ] || vm_die "cannot resolve $meta to a versioned kernel package"
fi

tree="$cache/$kpkg"
if complete "$tree"; then
    echo "$kpkg" >"$cache/current"
    report "$tree"
fi

# Download the .deb once (apt-get download checks it against the archive's hashes).
mkdir -p "$cache/deb"
deb=$(ls "$cache/deb/${kpkg}_"*.deb 2>/dev/null | head -n 1 || true)
if [ -n "$deb" ] && ! dpkg-deb --info "$deb" >/dev/null 2>&1; then
    vm_log "discarding the damaged $deb"
    rm -f "$deb"
    deb=""
fi
if [ -z "$deb" ]; then
    vm_log "downloading $kpkg"
    # As root, apt would drop to the _apt user, who may not be able to write here.
    if ! (cd "$cache/deb" && apt-get download -q -o APT::Sandbox::User="$(id -un)" "$kpkg" >&2); then
        # Stale lists name a version the archive no longer holds: refresh them once.
        update_lists
        kpkg=$(resolve || true)
        [ -n "$kpkg" ] || use_cached_or_die "cannot resolve $meta"
        tree="$cache/$kpkg"
        if complete "$tree"; then
            echo "$kpkg" >"$cache/current"
            report "$tree"
        fi
        (cd "$cache/deb" && apt-get download -q -o APT::Sandbox::User="$(id -un)" "$kpkg" >&2) \
            || use_cached_or_die "apt-get download $kpkg failed"
    fi
    deb=$(ls "$cache/deb/${kpkg}_"*.deb | head -n 1)
fi

# Extract only the kernel image and the modules the tests load: the whole package is ~400 MB
# unpacked.
vm_log "extracting $(basename "$deb")"
tmp="$tree.tmp"
rm -rf "$tmp"
mkdir -p "$tmp"
dpkg-deb --fsys-tarfile "$deb" \
    | tar -x -C "$tmp" --wildcards './boot/vmlinuz-*' '*/kernel/drivers/comedi/*' \
        '*/kernel/drivers/virtio/*' '*/kernel/net/9p/*' '*/kernel/fs/9p/*' '*/kernel/fs/netfs/*' \
        '*/kernel/fs/fscache/*' '*/kernel/fs/overlayfs/*' \
    || vm_die "extracting $deb failed"
echo "$layout" >"$tmp/.complete"
rm -rf "$tree"
mv "$tmp" "$tree"
echo "$kpkg" >"$cache/current"
report "$tree"
