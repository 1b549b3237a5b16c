#!/bin/sh
# run_vm.sh -k VMLINUZ -i INITRD -l LOG [-t TIMEOUT_S] [-a EXTRA_KERNEL_ARGS] [-m MEM_MB] [-s CPUS]
#           [-q EXTRA_QEMU_ARGS]
#
# Boots the kernel with the initramfs under qemu, with the serial console on stdout and in LOG,
# and exits with the guest test's status, read from the "SUSPD-VM-RESULT rc=N" line /init prints.
# No such line (the guest hung, crashed or timed out) gives a non-zero status:
#   124 qemu was stopped by the timeout, 126 qemu failed to start or the marker is missing.
# KVM is used when /dev/kvm is usable, TCG otherwise (SUSPD_VM_ACCEL=tcg|kvm overrides).
# Timing inside the guest is emulated: use the VM for correctness, never for latency.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
. "$here/lib.sh"

usage() {
    echo "usage: $0 -k VMLINUZ -i INITRD -l LOG [-t TIMEOUT_S] [-a EXTRA_KERNEL_ARGS] [-m MEM_MB] [-s CPUS] [-q EXTRA_QEMU_ARGS]" >&2
    exit 2
}
kernel="" initrd="" log="" timeout_s=240 extra="" mem=512 cpus=2 qextra=""
while getopts k:i:l:t:a:m:s:q:h opt; do
    case $opt in
        k) kernel=$OPTARG ;;
        i) initrd=$OPTARG ;;
        l) log=$OPTARG ;;
        t) timeout_s=$OPTARG ;;
        a) extra=$OPTARG ;;
        m) mem=$OPTARG ;;
        s) cpus=$OPTARG ;;
        q) qextra=$OPTARG ;;
        *) usage ;;
    esac
done
[ -f "$kernel" ] && [ -f "$initrd" ] && [ -n "$log" ] || usage

vm_need_pkgs qemu-system-x86

# True when KVM really runs a guest here. An accessible /dev/kvm is not enough: under some
# nested hypervisors the guest never gets past the BIOS (no kernel line in minutes, while TCG
# boots in seconds). The probe boots the kernel without an initramfs under KVM; a working KVM
# prints its banner within a second or two. The answer is kept for this boot of the host.
kvm_boots() {
    [ -c /dev/kvm ] && [ -r /dev/kvm ] && [ -w /dev/kvm ] || return 1
    local boot stamp
    boot=$(cat /proc/sys/kernel/random/boot_id 2>/dev/null || echo unknown)
    stamp="$(dirname "$kernel")/.kvm-probe-$boot"
    if [ ! -f "$stamp" ]; then
        if timeout --kill-after=5 20 qemu-system-x86_64 -accel kvm -cpu max -m 256 -kernel "$kernel" \
            -append "console=ttyS0 panic=-1" -nographic -no-reboot -nic none </dev/null 2>/dev/null |
            tr -d '\r' | grep -a -q -m1 "Linux version"; then
            echo kvm >"$stamp.tmp"
        else
            echo tcg >"$stamp.tmp"
            vm_log "KVM is present but did not boot the kernel within 20 s: using TCG (SUSPD_VM_ACCEL=kvm forces it)"
        fi
        mv -f "$stamp.tmp" "$stamp" 2>/dev/null || true
    fi
    [ "$(cat "$stamp" 2>/dev/null)" = kvm ]
}

accel=${SUSPD_VM_ACCEL:-}
if [ -z "$accel" ]; then
    if kvm_boots; then accel=kvm; else accel=tcg; fi
fi

mkdir -p "$(dirname "$log")"
vm_log "booting $(basename "$kernel") with $(basename "$initrd") ($accel, $cpus CPUs, ${mem} MiB, timeout ${timeout_s} s)"
# The serial console goes to stdout (seen under `ctest -V`) and to LOG; qemu's own status to LOG.qemu-rc.
{
    set +e
    # shellcheck disable=SC2086  # EXTRA_QEMU_ARGS is a list of options (no spaces inside one)
    timeout --kill-after=10 "$timeout_s" \
        qemu-system-x86_64 -accel "$accel" -cpu max -smp "$cpus" -m "$mem" \
        -kernel "$kernel" -initrd "$initrd" \
        -append "console=ttyS0 rdinit=/init panic=-1 quiet $extra" \
        -nographic -no-reboot -nic none $qextra </dev/null 2>&1
    echo $? >"$log.qemu-rc"
} | tee "$log"

qemu_rc=$(cat "$log.qemu-rc")
rm -f "$log.qemu-rc"
rc=$(tr -d '\r' <"$log" | sed -n 's/.*SUSPD-VM-RESULT rc=\([0-9][0-9]*\).*/\1/p' | tail -n 1)
if [ -z "$rc" ]; then
    if [ "$qemu_rc" -eq 124 ] || [ "$qemu_rc" -eq 137 ]; then
        vm_log "timed out after ${timeout_s} s without a result line (log: $log)"
        exit 124
    fi
    vm_log "no SUSPD-VM-RESULT line (qemu exited with $qemu_rc; log: $log)"
    exit 126
fi
vm_log "guest test exited with $rc (log: $log)"
exit "$rc"
