#!/usr/bin/env bash
# Builds the fuzz targets with clang (ASan + UBSan + libFuzzer) in BUILD_DIR, replays
# a target's seed corpus, then fuzzes it for SECONDS. Exit status non-zero on any finding
# (a crash, a sanitizer report, an exception other than ConfigError, a leak, a timeout).
#
#   tests/fuzz/run_fuzz.sh BUILD_DIR --build                 # configure + build only
#   tests/fuzz/run_fuzz.sh BUILD_DIR fuzz_config_loader 30
#   tests/fuzz/run_fuzz.sh BUILD_DIR fuzz_overrides 30
#
# Works from a fresh clone and is idempotent: BUILD_DIR is configured once and rebuilt
# incrementally; concurrent calls (CTest -j) wait for each other's build. New inputs the
# fuzzer finds go to BUILD_DIR/corpus-TARGET, crashes to BUILD_DIR/artifacts/; the source
# tree is never written. Environment: SUSPD_FUZZ_CXX (default clang++), SUSPD_FUZZ_JOBS (2).
set -euo pipefail

usage() { echo "usage: $0 BUILD_DIR --build | BUILD_DIR TARGET [SECONDS]" >&2; exit 2; }
[[ $# -ge 2 ]] || usage
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
mkdir -p "$1"
build=$(cd "$1" && pwd)
target=$2
seconds=${3:-30}
targets=(fuzz_config_loader fuzz_overrides fuzz_protocol fuzz_recording fuzz_tune_args)
targets+=(fuzz_web_command fuzz_web_listen)
cxx=${SUSPD_FUZZ_CXX:-clang++}

build_targets() {
  command -v "$cxx" >/dev/null || { echo "run_fuzz: $cxx not found (apt-get install clang libclang-rt-14-dev)" >&2; exit 1; }
  if [[ ! -f "$build/CMakeCache.txt" ]]; then
    CXX=$cxx cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSUSPD_FUZZ=ON >"$build/configure.log" 2>&1 ||
      { cat "$build/configure.log" >&2; echo "run_fuzz: configure failed (is libclang-rt-14-dev installed?)" >&2; exit 1; }
  else
    # Regenerate first: make has already read the old Makefile when cmake regenerates it
    # inside the build, so a target added since would be "no rule to make target".
    cmake "$build" >"$build/configure.log" 2>&1 || { cat "$build/configure.log" >&2; exit 1; }
  fi
  cmake --build "$build" -j"${SUSPD_FUZZ_JOBS:-2}" --target "${targets[@]}"
}

# One build at a time per BUILD_DIR (CTest runs the targets in parallel).
exec 9>"$build/.run_fuzz.lock"
flock 9
build_targets
flock -u 9
[[ $target == --build ]] && exit 0

bin=$build/$target
seeds=$here/corpus/$target
[[ -x $bin && -d $seeds ]] || { echo "run_fuzz: unknown target '$target' (known: ${targets[*]})" >&2; exit 2; }

export ASAN_OPTIONS=${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
mkdir -p "$build/corpus-$target" "$build/artifacts"
common=(-timeout=10 -rss_limit_mb=2048 -max_len=16384 "-artifact_prefix=$build/artifacts/$target-")

# 1. The seeds, each once: the shipped files and the regression inputs must pass.
mapfile -d '' files < <(find "$seeds" -type f -print0 | sort -z)
echo "run_fuzz: $target: replaying ${#files[@]} seeds"
"$bin" "${common[@]}" "${files[@]}"

# 2. Fuzz for a bounded time, starting from the seeds and what earlier runs found.
echo "run_fuzz: $target: fuzzing for $seconds s"
"$bin" "${common[@]}" -max_total_time="$seconds" -print_final_stats=1 "$build/corpus-$target" "$seeds"
