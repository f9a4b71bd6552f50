#!/usr/bin/env bash
# Installs what dvm needs, builds it, and runs every test: once in the release build and
# once under address + undefined-behaviour sanitizers. Real-media tests read ../shared/media
# and skip when it is absent.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
jobs="$(nproc)"

echo "== release build" >&2
bash scripts/build.sh release
ctest --test-dir build/release --output-on-failure -j"$jobs" --timeout 600

if [ "${DVM_SKIP_SANITIZE:-0}" != "1" ]; then
  echo "== sanitizer build (address, undefined)" >&2
  bash scripts/build.sh asan
  # Third-party libraries (OpenCV, FFmpeg, espeak-ng) keep process-lifetime allocations;
  # leak reports from them would drown ours, so LeakSanitizer stays off here.
  ASAN_OPTIONS="detect_leaks=0:abort_on_error=0:strict_string_checks=1" \
  UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1" \
    ctest --test-dir build/asan --output-on-failure -j"$jobs" --timeout 900
fi
