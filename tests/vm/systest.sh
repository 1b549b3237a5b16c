#!/bin/sh
# systest.sh -C CACHE_DIR -w WORK_DIR -d SUSPD_DEB [-t TIMEOUT_S] [FILE|SRC=NAME]...
#
# The system test (CTest vm_systemd): suspd's Debian package under systemd as PID 1, in the
# PREEMPT_RT kernel under qemu, on comedi_test. fetch_kernel.sh (the kernel, once) ->
# make_rootfs.sh (a Debian root with systemd, once) -> the test share WORK_DIR/share (the
# package, systest_guest.sh, its unit and config, the comedi modules, each FILE) -> an
# initramfs whose /init (init_systemd.sh) mounts the root under an overlay and starts
# systemd -> run_vm.sh. Exits with the status systest_guest.sh reports; the serial log is
# WORK_DIR/vm_systemd.log. Run it as root (or with passwordless sudo for debootstrap, and qemu
# able to read the root's root-only files, e.g. /etc/shadow for useradd in the guest).
set -eu
here=$(cd "$(dirname "$0")" && pwd)
. "$here/lib.sh"

usage() {
    echo "usage: $0 -C CACHE_DIR -w WORK_DIR -d SUSPD_DEB [-t TIMEOUT_S] [FILE]..." >&2
    exit 2
}
cache="" work="" deb="" timeout_s=300
while getopts C:w:d:t:h opt; do
    case $opt in
        C) cache=$OPTARG ;;
        w) work=$OPTARG ;;
        d) deb=$OPTARG ;;
        t) timeout_s=$OPTARG ;;
        *) usage ;;
    esac
done
shift $((OPTIND - 1))
[ -n "$cache" ] && [ -n "$work" ] && [ -n "$deb" ] || usage
[ -f "$deb" ] || vm_die "no package $deb (the package_deb test builds it)"

vm_kernel "$cache"
rootfs=$("$here/make_rootfs.sh" "$cache" | sed -n 's/^ROOTFS=//p')
[ -d "$rootfs" ] || vm_die "make_rootfs.sh gave no root filesystem"

# The share the guest mounts read-only at /opt/suspd-test.
mkdir -p "$work"
work=$(cd "$work" && pwd)
share="$work/share"
rm -rf "$share"
mkdir -p "$share/modules"
cp "$deb" "$share/suspd.deb"
cp "$here/systest_guest.sh" "$here/suspd-systest.service" "$here/systest-bench.yaml" "$here/systest-gains.yaml" "$share/"
for m in comedi comedi_test; do
    ko=$(vm_module "$modules" "$m")
    cp "$ko" "$share/modules/"
done
for f in "$@"; do
    [ -f "$f" ] || vm_die "no such file: $f"
    cp "$f" "$share/"
done

# The initramfs only brings up the shared root: virtio-pci, 9p and overlay, in load order.
kmods="virtio_ring virtio virtio_pci_legacy_dev virtio_pci_modern_dev virtio_pci netfs fscache 9pnet 9pnet_virtio 9p overlay"
kflags=""
for m in $kmods; do kflags="$kflags -k $m"; done
# shellcheck disable=SC2086  # "-k NAME" pairs
"$here/make_initramfs.sh" -m "$modules" -n $kflags "$work/vm_systemd.cpio.gz" "$here/init_systemd.sh"

# security_model=none: the guest sees the host's owners and modes (root's tree, made by
# debootstrap); readonly: the cache is never written, the overlay takes every write.
fs="-virtfs local,path=$rootfs,mount_tag=suspdroot,security_model=none,readonly=on,multidevs=remap"
fs="$fs -virtfs local,path=$share,mount_tag=suspdtest,security_model=none,readonly=on"
exec "$here/run_vm.sh" -k "$vmlinuz" -i "$work/vm_systemd.cpio.gz" -l "$work/vm_systemd.log" \
    -t "$timeout_s" -m 1024 -q "$fs" -a "systemd.unit=multi-user.target systemd.show_status=0"
