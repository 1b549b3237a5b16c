#!/bin/sh
# /init of the VM test initramfs (packed by make_initramfs.sh). Brings up a real Comedi device
# (comedi_test), runs /etc/suspd-vm/cmd, prints "SUSPD-VM-RESULT rc=N" and powers off.
# run_vm.sh turns that marker line into its own exit status.

/bin/busybox --install -s
export PATH=/opt/suspd:/usr/sbin:/usr/bin:/sbin:/bin
mount -t proc proc /proc
mount -t sysfs sysfs /sys
mount -t devtmpfs devtmpfs /dev
# /tmp and /run stay on the initramfs (already a writable ramfs): a tmpfs over them would
# hide files packed there, such as a source tree that was cloned under /tmp.
mkdir -p /tmp /run
mkdir -p /dev/shm /dev/pts /var/tmp /var/lib
mount -t tmpfs tmpfs /dev/shm
# The kernel's built-in /dev/console may be missing; devtmpfs now has one.
exec </dev/console >/dev/console 2>&1
[ -f /etc/suspd-vm/env ] && . /etc/suspd-vm/env

finish() {
    echo "SUSPD-VM-RESULT rc=$1"
    sync
    poweroff -f
    sleep 5  # poweroff -f does not return; if it does, panic=-1 and -no-reboot end qemu
    exit "$1"
}

echo "SUSPD-VM kernel $(uname -r) realtime=$(cat /sys/kernel/realtime 2>/dev/null || echo 0) cpus=$(nproc)"

# Modules in the listed order (the kernel package has no modules.dep).
while IFS= read -r m; do
    if ! insmod "/lib/modules/suspd/$m.ko"; then
        echo "SUSPD-VM insmod $m failed"
        finish 125
    fi
done </etc/suspd-vm/modules

# comedi_test auto-configures on insmod on this kernel (noauto=0 is the default). If it did
# not, use a legacy minor instead: comedi_num_legacy_minors, noauto=1, then comedi_config.
if grep -qx comedi_test /etc/suspd-vm/modules && [ ! -e /sys/class/comedi/comedi0 ]; then
    echo "SUSPD-VM comedi_test did not auto-configure: configuring a legacy minor"
    rmmod comedi_test
    rmmod comedi
    insmod /lib/modules/suspd/comedi.ko comedi_num_legacy_minors=4 || finish 125
    insmod /lib/modules/suspd/comedi_test.ko noauto=1 || finish 125
    comedi_config /dev/comedi0 comedi_test 1000000,100000 || finish 125
fi

# devtmpfs normally makes the node; without it, make it from sysfs (MAJOR:MINOR).
if [ -e /sys/class/comedi/comedi0/dev ] && [ ! -c /dev/comedi0 ]; then
    dev=$(cat /sys/class/comedi/comedi0/dev)
    mknod /dev/comedi0 c "${dev%%:*}" "${dev##*:}"
fi
dmesg | grep -i comedi | sed 's/^/SUSPD-VM dmesg: /'
ls -l /dev/comedi* 2>/dev/null | sed 's/^/SUSPD-VM /'

if [ ! -f /etc/suspd-vm/cmd ]; then
    echo "SUSPD-VM no guest command in /etc/suspd-vm/cmd"
    finish 127
fi
echo "SUSPD-VM running: $(cat /etc/suspd-vm/cmd)"
cd /tmp || finish 126
sh /etc/suspd-vm/cmd
finish $?
