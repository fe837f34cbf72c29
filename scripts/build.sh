#!/usr/bin/env bash
# Bootstraps the dependencies (scripts/bootstrap.sh) and builds plunge in build/ (Release).
# Idempotent: a second run reuses the packages, the cached Kokkos and the build folder.
# PLUNGE_BACKEND=cuda: a compile check for CUDA (sm_80) in build-cuda/: Kokkos with CUDA, the
# library, the CLI and tests/cuda/all_kernels.cpp (every kernel instantiated once); no tests or
# benchmarks, and no GPU needed.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
backend=${PLUNGE_BACKEND:-openmp}
options=()
if [ "$backend" = cuda ]; then
  build=${PLUNGE_BUILD_DIR:-$root/build-cuda}
  export PATH="${CUDA_HOME:-/usr/local/cuda}/bin:$PATH"
  options=(-DPLUNGE_ENABLE_TESTS=OFF -DPLUNGE_ENABLE_BENCH=OFF -DPLUNGE_ENABLE_KERNEL_CHECK=ON)
elif [ -n "${PLUNGE_SANITIZE:-}" ]; then
  # scripts/test.sh --sanitize: ASan + UBSan in build-sanitize/, warnings as errors (so that CI
  # keeps -Wall -Wextra clean), no benchmarks or long tests.
  build=${PLUNGE_BUILD_DIR:-$root/build-sanitize}
  options=(-DPLUNGE_SANITIZE=ON -DPLUNGE_WERROR=ON -DPLUNGE_ENABLE_BENCH=OFF -DPLUNGE_ENABLE_LONG_TESTS=OFF)
else
  build=${PLUNGE_BUILD_DIR:-$root/build}
fi
kokkos_line=$(bash "$root/scripts/bootstrap.sh" | tail -n 1)
kokkos_root=${kokkos_line#KOKKOS_ROOT=}
# Configured when new, when the Kokkos changed, and always for the CUDA and sanitized builds, so
# that their options reach a build folder made before them (a few seconds; nothing is rebuilt).
if [ ! -f "$build/CMakeCache.txt" ] || ! grep -q "^Kokkos_ROOT:PATH=$kokkos_root\$" "$build/CMakeCache.txt" ||
   [ ${#options[@]} -gt 0 ]; then
  echo "[build] configuring $build with Kokkos from $kokkos_root" >&2
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DKokkos_ROOT:PATH="$kokkos_root" \
    ${options[@]+"${options[@]}"} >&2
fi
echo "[build] building in $build" >&2
cmake --build "$build" -j"$(nproc)" >&2
