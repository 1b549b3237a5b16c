# Shared helpers of the VM test scripts (sourced, not run).
# Each script installs what it needs itself, because CI starts from a fresh Debian machine.

vm_log() { printf '%s: %s\n' "${0##*/}" "$*" >&2; }
vm_die() { vm_log "error: $*"; exit 2; }

# Runs a command as root: directly when we are root, else through passwordless sudo.
vm_as_root() {
    if [ "$(id -u)" -eq 0 ]; then
        "$@"
    elif command -v sudo >/dev/null 2>&1 && sudo -n true 2>/dev/null; then
        sudo -n "$@"
    else
        vm_die "need root (or passwordless sudo) to run: $*"
    fi
}

# vm_kernel CACHE_DIR: sets vmlinuz and modules from fetch_kernel.sh (downloading once).
vm_kernel() {
    kinfo=$("${here:?}/fetch_kernel.sh" "$1")
    vmlinuz=$(printf '%s\n' "$kinfo" | sed -n 's/^VMLINUZ=//p')
    modules=$(printf '%s\n' "$kinfo" | sed -n 's/^MODULES=//p')
    [ -f "$vmlinuz" ] && [ -d "$modules" ] || vm_die "fetch_kernel.sh gave no kernel: $kinfo"
}

# vm_module MODULES_DIR NAME: prints the path of NAME.ko (the package has no modules.dep).
vm_module() {
    ko=$(find "$1" -name "$2.ko" | head -n 1)
    [ -n "$ko" ] || vm_die "module $2.ko not found under $1"
    printf '%s\n' "$ko"
}

# vm_need_pkgs PKG...: installs the Debian packages that are missing, and only those.
# `apt-get update` runs only when something is missing, so a provisioned machine stays offline.
vm_need_pkgs() {
    missing=""
    for pkg in "$@"; do
        if ! dpkg -s "$pkg" 2>/dev/null | grep -q '^Status: install ok installed'; then
            missing="$missing $pkg"
        fi
    done
    [ -z "$missing" ] && return 0
    vm_log "installing:$missing"
    vm_as_root env DEBIAN_FRONTEND=noninteractive apt-get update -qq \
        || vm_die "apt-get update failed"
    # shellcheck disable=SC2086  # word splitting of the package list is intended
    vm_as_root env DEBIAN_FRONTEND=noninteractive \
        apt-get install -y -qq --no-install-recommends $missing \
        || vm_die "apt-get install failed:$missing"
}
