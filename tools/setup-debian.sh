#!/usr/bin/env bash
# Installs what suspd needs to build, test and run on Debian (bookworm). Idempotent:
# apt-get runs only when a package is missing. Uses sudo when not root.
set -euo pipefail

PKGS=(
  build-essential cmake pkg-config
  libeigen3-dev libyaml-cpp-dev libspdlog-dev libfmt-dev catch2
  libcomedi-dev libcomedi0
  libcli11-dev nlohmann-json3-dev
  libmatio-dev zlib1g-dev
  libnlopt-cxx-dev
  clang libclang-rt-14-dev
  python3 python3-numpy python3-matplotlib python3-scipy
  # The Debian package (cmake --build build --target package) and its tests: dpkg-shlibdeps and
  # file for CPack's Depends, lintian, systemd-analyze for the unit.
  dpkg-dev file lintian systemd
  # suspd web: the HTTP server (cpp-httplib, server-sent events), Node.js and npm for the
  # page's plotting library (uPlot, embedded at build time) and Chromium for the browser tests.
  libcpp-httplib-dev chromium
)
# A machine with its own Node.js (npm on PATH) keeps it; otherwise Debian's.
command -v npm >/dev/null 2>&1 || PKGS+=(nodejs npm)
# The VM tests (real Comedi in qemu) and the latency benchmark.
if [[ "${SUSPD_SETUP_VM:-1}" == "1" ]]; then
  PKGS+=(qemu-system-x86 busybox-static cpio rt-tests)
fi

missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  SUDO=""
  [[ $(id -u) -eq 0 ]] || SUDO="sudo"
  echo "setup: installing ${missing[*]}"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# The npm packages pinned in package.json / package-lock.json (uPlot, playwright-core), into
# node_modules/ beside this script's repository. Exactly the lock's versions (npm ci); no
# install scripts run and no browser is downloaded (the tests use Debian's chromium).
# Re-run only when the lock changed since the last install.
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
stamp="$repo/node_modules/.suspd-lock.sha256"
want="$(sha256sum "$repo/package-lock.json" | cut -d' ' -f1)"
if [[ ! -f "$stamp" || "$(cat "$stamp")" != "$want" || ! -f "$repo/node_modules/uplot/dist/uPlot.iife.min.js" ]]; then
  echo "setup: npm ci (uplot, playwright-core)"
  (cd "$repo" && PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD=1 npm ci --ignore-scripts --no-audit --no-fund --loglevel=error)
  echo "$want" > "$stamp"
fi
