#!/bin/sh
# vm_test.sh -C CACHE_DIR -w WORK_DIR -n NAME -c GUEST_COMMAND [-t TIMEOUT_S] [-k MODULE]...
#            [-x HOST_CHECK] [FILE|SRC=DEST]...
#
# One VM test end to end: fetch_kernel.sh (once per cache) -> make_initramfs.sh (init.sh, the
# comedi modules, the FILEs, GUEST_COMMAND) -> run_vm.sh. Leaves WORK_DIR/NAME.cpio.gz and the
# serial log WORK_DIR/NAME.log, and exits with the guest command's status; or, when the guest
# passed and HOST_CHECK (a shell command line) is given, with the status of HOST_CHECK run on
# the host with the serial log's path appended as its last argument.
# FILE and SRC=DEST are as in make_initramfs.sh: FILE lands in /opt/suspd/, on the guest's PATH.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
. "$here/lib.sh"

usage() {
    echo "usage: $0 -C CACHE_DIR -w WORK_DIR -n NAME -c GUEST_COMMAND [-t TIMEOUT_S] [-k MODULE]... [-x HOST_CHECK] [FILE|SRC=DEST]..." >&2
    exit 2
}
cache="" work="" name="" cmd="" timeout_s=240 kflags="" check=""
while getopts C:w:n:c:t:k:x:h opt; do
    case $opt in
        C) cache=$OPTARG ;;
        w) work=$OPTARG ;;
        n) name=$OPTARG ;;
        c) cmd=$OPTARG ;;
        t) timeout_s=$OPTARG ;;
        k) kflags="$kflags -k $OPTARG" ;;
        x) check=$OPTARG ;;
        *) usage ;;
    esac
done
shift $((OPTIND - 1))
[ -n "$cache" ] && [ -n "$work" ] && [ -n "$name" ] && [ -n "$cmd" ] || usage

vm_kernel "$cache"

mkdir -p "$work"
# shellcheck disable=SC2086  # $kflags holds "-k NAME" pairs without spaces in the names
"$here/make_initramfs.sh" -m "$modules" $kflags -c "$cmd" "$work/$name.cpio.gz" "$here/init.sh" "$@"
log="$work/$name.log"
[ -n "$check" ] || exec "$here/run_vm.sh" -k "$vmlinuz" -i "$work/$name.cpio.gz" -l "$log" -t "$timeout_s"
rc=0
"$here/run_vm.sh" -k "$vmlinuz" -i "$work/$name.cpio.gz" -l "$log" -t "$timeout_s" || rc=$?
[ "$rc" -eq 0 ] || exit "$rc"
vm_log "host check: $check $log"
# shellcheck disable=SC2086  # HOST_CHECK is a command line: split into words on purpose
exec $check "$log"
