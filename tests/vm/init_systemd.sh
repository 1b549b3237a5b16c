#!/bin/sh
# /init of the system test's initramfs (packed by make_initramfs.sh -n with the virtio, 9p and
# overlay modules). Mounts the cached Debian root (make_rootfs.sh; 9p tag suspdroot,
# read-only) under a tmpfs overlay, the test share (tag suspdtest: the package, the guest
# script, the comedi modules) at /opt/suspd-test, enables the test unit and hands over to
# systemd as PID 1. The comedi modules are not loaded here: the guest script loads them when
# its "no card yet" part is done.

/bin/busybox --install -s
export PATH=/usr/sbin:/usr/bin:/sbin:/bin
mount -t proc proc /proc
mount -t sysfs sysfs /sys
mount -t devtmpfs devtmpfs /dev
exec </dev/console >/dev/console 2>&1

fail() {
    echo "SUSPD-VM init: $*"
    echo "SUSPD-VM-RESULT rc=125"
    poweroff -f
    sleep 5
}

while IFS= read -r m; do
    insmod "/lib/modules/suspd/$m.ko" || fail "insmod $m failed"
done </etc/suspd-vm/modules

mkdir -p /lower /rw /newroot
# msize: 9p's default 8 KiB messages make every read a round trip through the emulator.
p9="trans=virtio,version=9p2000.L,msize=262144"
mount -t 9p -o "$p9,ro,cache=loose" suspdroot /lower || fail "cannot mount the root share"
mount -t tmpfs -o mode=0755 tmpfs /rw || fail "cannot mount the overlay's tmpfs"
mkdir -p /rw/upper /rw/work
mount -t overlay overlay -o lowerdir=/lower,upperdir=/rw/upper,workdir=/rw/work /newroot \
    || fail "cannot mount the overlay"
mkdir -p /newroot/opt/suspd-test
mount -t 9p -o "$p9,ro" suspdtest /newroot/opt/suspd-test || fail "cannot mount the test share"

etc=/newroot/etc/systemd/system
cp /newroot/opt/suspd-test/suspd-systest.service "$etc/" || fail "no test unit on the share"
mkdir -p "$etc/multi-user.target.wants"
ln -sf ../suspd-systest.service "$etc/multi-user.target.wants/suspd-systest.service"
# Nobody logs in: no getty on the serial console the results go to.
ln -sf /dev/null "$etc/serial-getty@ttyS0.service"
ln -sf /dev/null "$etc/getty@tty1.service"
echo suspd-vm >/newroot/etc/hostname

mount --move /dev /newroot/dev
umount /sys
umount /proc
echo "SUSPD-VM init: switching to systemd"
exec switch_root /newroot /lib/systemd/systemd
