#!/usr/bin/env bash
# Installs what is missing, builds, and runs the whole test suite twice:
# Release, then with AddressSanitizer + UndefinedBehaviorSanitizer.
#   scripts/test.sh            both configurations
#   scripts/test.sh --fast     Release only
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc 2>/dev/null || echo 2)
# Each stage's wall time, printed at the end, so a slow CI run shows where its minutes went.
stages=()
stage() {
  local t0=$SECONDS rc=0
  "$@" || rc=$?
  stages+=("$(printf '%5d s  %s%s' $((SECONDS - t0)) "$*" "$( ((rc)) && echo " (failed: exit $rc)")")")
  return $rc
}
report() { printf 'test.sh: stage times\n'; printf '  %s\n' "${stages[@]}"; printf '%5d s  total\n' "$SECONDS"; }
trap report EXIT

stage scripts/install-deps.sh
stage cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
stage cmake --build build -j"$jobs"
stage ctest --test-dir build --output-on-failure -j"$jobs"

if [[ "${1:-}" != "--fast" ]]; then
  stage cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSINTER_SANITIZE=ON
  stage cmake --build build-asan -j"$jobs"
  # Under the sanitizers the tests labelled `long` are left to the Release stage (tests/CMakeLists.txt names
  # them): their code runs here in shorter tests, and CI's 20-minute budget cannot spare their sanitized time.
  export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
  stage ctest --test-dir build-asan --output-on-failure -j"$jobs" -LE long
fi
