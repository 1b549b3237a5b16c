#!/bin/sh
# make_initramfs.sh [-m MODULES_DIR] [-n] [-k MODULE]... [-c GUEST_COMMAND] OUT.cpio.gz INIT_SCRIPT [FILE...]
#
# Packs a busybox initramfs for the VM tests:
#   /init                   INIT_SCRIPT (tests/vm/init.sh is the generic one)
#   /bin/busybox, /bin/sh   static busybox; /init runs `busybox --install -s` for the rest
#   /lib/modules/suspd/     comedi.ko, comedi_test.ko (not with -n) and every -k MODULE, found
#                           under MODULES_DIR (default $SUSPD_VM_MODULES, e.g. the MODULES= line
#                           of fetch_kernel.sh)
#   /etc/suspd-vm/modules   their names, in the order /init insmods them
#   /etc/suspd-vm/cmd       GUEST_COMMAND (a shell command line) that /init runs as the test
#   /etc/suspd-vm/env       LD_LIBRARY_PATH for the copied libraries
#   FILE                    copied to /opt/suspd/BASENAME (on the guest's PATH), or
#   SRC=DEST                copied to the absolute guest path DEST; a directory is copied whole.
# Dynamically linked programs work as built: every ELF file's shared libraries (from ldd) and
# its dynamic loader are copied to the same paths in the image.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
. "$here/lib.sh"

usage() {
    echo "usage: $0 [-m MODULES_DIR] [-n] [-k MODULE]... [-c GUEST_COMMAND] OUT.cpio.gz INIT_SCRIPT [FILE|SRC=DEST]..." >&2
    exit 2
}

moddir=${SUSPD_VM_MODULES:-}
modules=""
default_modules="comedi comedi_test"
cmd=""
while getopts m:nk:c:h opt; do
    case $opt in
        m) moddir=$OPTARG ;;
        n) default_modules="" ;;
        k) modules="$modules $OPTARG" ;;
        c) cmd=$OPTARG ;;
        *) usage ;;
    esac
done
shift $((OPTIND - 1))
modules="$default_modules$modules"
[ $# -ge 2 ] || usage
out=$1
init=$2
shift 2
[ -f "$init" ] || vm_die "no init script $init"
[ -n "$moddir" ] && [ -d "$moddir" ] || vm_die "no module directory (-m or SUSPD_VM_MODULES): '$moddir'"

# busybox-static is the only host package needed (cpio and gzip come with it or with Debian).
vm_need_pkgs busybox-static
bb=/bin/busybox
"$bb" --list | grep -qx cpio || vm_die "$bb has no cpio applet"

stage=$(mktemp -d "${TMPDIR:-/tmp}/suspd-initramfs.XXXXXX")
trap 'rm -rf "$stage" "$stage.libdirs" "$stage.files"' EXIT
mkdir -p "$stage/bin" "$stage/sbin" "$stage/usr/bin" "$stage/usr/sbin" "$stage/proc" "$stage/sys" \
    "$stage/dev" "$stage/tmp" "$stage/run" "$stage/etc/suspd-vm" "$stage/lib/modules/suspd" \
    "$stage/opt/suspd"
cp "$bb" "$stage/bin/busybox"
ln -s busybox "$stage/bin/sh"
cp "$init" "$stage/init"
chmod 755 "$stage/init"

# Kernel modules, in load order (the package has no modules.dep).
: >"$stage/etc/suspd-vm/modules"
for m in $modules; do
    ko=$(vm_module "$moddir" "$m")
    cp "$ko" "$stage/lib/modules/suspd/"
    echo "$m" >>"$stage/etc/suspd-vm/modules"
done

# The guest command, run by /init with sh.
if [ -n "$cmd" ]; then
    printf '%s\n' "$cmd" >"$stage/etc/suspd-vm/cmd"
fi

# Program files: FILE -> /opt/suspd/BASENAME, SRC=DEST -> DEST.
add_file() {
    src=$1
    dest=$2
    [ -e "$src" ] || vm_die "no such file: $src"
    mkdir -p "$stage$(dirname "$dest")"
    cp -RL "$src" "$stage$dest"
}
for f in "$@"; do
    case $f in
        *=/*) add_file "${f%%=*}" "${f#*=}" ;;
        *=*) vm_die "destination of $f must be absolute" ;;
        *) add_file "$f" "/opt/suspd/$(basename "$f")" ;;
    esac
done
# comedi_config configures comedi_test when the kernel does not auto-configure it (see init.sh).
if [ -x /usr/sbin/comedi_config ]; then
    cp /usr/sbin/comedi_config "$stage/usr/sbin/"
fi

# Shared libraries of every dynamically linked ELF file, at the paths the host resolved
# (ldd lists the transitive closure, so one pass over the program files suffices).
copy_deps() {
    # ldd fails on static executables and on non-ELF files: nothing to copy then.
    deps=$(ldd "$1" 2>/dev/null) || return 0
    printf '%s\n' "$deps" | awk '
        $2 == "=>" && $3 ~ /^\// { print $3 }
        $1 ~ /^\// { print $1 }' | while IFS= read -r lib; do
        [ -e "$stage$lib" ] && continue
        mkdir -p "$stage$(dirname "$lib")"
        cp -L "$lib" "$stage$lib"
        dirname "$lib" >>"$stage.libdirs"
    done
}
: >"$stage.libdirs"
find "$stage" -type f ! -path "$stage/lib/modules/*" ! -path "$stage/bin/busybox" >"$stage.files"
while IFS= read -r f; do
    case $(head -c 4 "$f" | od -An -c | tr -d ' ') in
        177ELF) copy_deps "$f" ;;
    esac
done <"$stage.files"
# Debug information only makes the image bigger and slower to pack (strip is optional).
if command -v strip >/dev/null 2>&1; then
    find "$stage" -type f ! -path "$stage/lib/modules/*" ! -path "$stage/bin/busybox" | while IFS= read -r f; do
        case $(head -c 4 "$f" | od -An -c | tr -d ' ') in
            177ELF) strip --strip-debug "$f" 2>/dev/null || true ;;
        esac
    done
fi
ld_path=$(sort -u "$stage.libdirs" | paste -sd: -)
printf 'export LD_LIBRARY_PATH=%s\n' "$ld_path" >"$stage/etc/suspd-vm/env"
rm -f "$stage.libdirs" "$stage.files"

mkdir -p "$(dirname "$out")"
(cd "$stage" && find . | LC_ALL=C sort | "$bb" cpio -o -H newc 2>/dev/null) | gzip -1 >"$out.tmp"
mv "$out.tmp" "$out"
# shellcheck disable=SC2086  # one word per module name
vm_log "wrote $out ($(du -k "$out" | cut -f1) KiB; modules:$(printf ' %s' $modules))"
