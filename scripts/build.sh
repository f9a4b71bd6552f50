#!/usr/bin/env bash
# Configures and builds dvm into build/<name> (default: build/release).
#   scripts/build.sh [release|asan] [extra cmake arguments…]
set -euo pipefail
cd "$(dirname "$0")/.."
kind="${1:-release}"
shift || true
case "$kind" in
  release) flags=(-DCMAKE_BUILD_TYPE=Release) ;;
  # -O1, as the sanitizer documentation advises: it keeps stack traces readable and
  # compiles the Ceres and OpenCV templates much faster than -O3.
  asan)    flags=(-DCMAKE_BUILD_TYPE=Release "-DCMAKE_CXX_FLAGS_RELEASE=-O1 -DNDEBUG" -DDVM_SANITIZE=ON
                  -DDVM_BUILD_BENCH=OFF) ;;
  *) echo "build.sh: unknown build kind '$kind' (release or asan)" >&2; exit 2 ;;
esac
cmake -S . -B "build/$kind" "${flags[@]}" "$@" >/dev/null
cmake --build "build/$kind" -j"$(nproc)"
