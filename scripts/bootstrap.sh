#!/usr/bin/env bash
# One idempotent step that makes this machine able to build plunge (docs/architecture.md section 8).
#  - installs the Debian packages plunge builds against (only those missing);
#  - where no Kokkos with the OpenMP backend is found, builds Kokkos from the source of
#    Debian's trilinos package (Debian's binary libtrilinos-kokkos-dev has only Serial)
#    into a cache folder that later runs reuse.
#  - PLUNGE_BACKEND=cuda: the same Kokkos 3.4.1 with the CUDA (+ Serial) backend for sm_80
#    (Kokkos_ARCH_AMPERE80; its PTX also runs on sm_90) into its own cache folder, patched for
#    CUDA 13 by scripts/kokkos-cuda13/*.patch. Needs the CUDA toolkit (CUDA_HOME, default
#    /usr/local/cuda); no GPU is needed to build.
# A user with their own Kokkos (CUDA/HIP/OpenMP) sets PLUNGE_KOKKOS_ROOT or Kokkos_ROOT
# and nothing is built.
# Prints the Kokkos prefix to use on its last line of stdout as KOKKOS_ROOT=<path>.
set -euo pipefail

log() { echo "[bootstrap] $*" >&2; }

CACHE_DIR=${PLUNGE_CACHE_DIR:-/var/cache/plunge}
BACKEND=${PLUNGE_BACKEND:-openmp}
case "$BACKEND" in
  openmp) KOKKOS_BACKENDS='OPENMP|CUDA|HIP' ;;
  cuda)   KOKKOS_BACKENDS='CUDA' ;;
  *) log "PLUNGE_BACKEND=$BACKEND: use openmp (default) or cuda"; exit 1 ;;
esac
KOKKOS_PREFIX_DEFAULT="$CACHE_DIR/kokkos-$BACKEND"
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
CUDA13_PATCHES=("$root"/scripts/kokkos-cuda13/*.patch)
if [ "$BACKEND" = cuda ]; then
  CUDA_HOME=${CUDA_HOME:-/usr/local/cuda}
  [ -x "$CUDA_HOME/bin/nvcc" ] || { log "PLUNGE_BACKEND=cuda needs nvcc: none in $CUDA_HOME/bin (set CUDA_HOME)"; exit 1; }
  export PATH="$CUDA_HOME/bin:$PATH"
fi
# What the completion stamp records: a CUDA install is reused only if built with these patches.
stamp_text() {
  echo "kokkos from $1"
  if [ "$BACKEND" = cuda ]; then (cd "$root/scripts/kokkos-cuda13" && sha256sum ./*.patch); fi
}

PACKAGES=(build-essential cmake pkg-config libeigen3-dev libhdf5-dev libgtest-dev googletest
          libbenchmark-dev libtomlplusplus-dev libcli11-dev libfmt-dev
          libplplot-dev plplot-driver-cairo python3-h5py dpkg-dev xz-utils)

# shellcheck source=scripts/packages.sh
source "$root/scripts/packages.sh"
ensure_packages "${PACKAGES[@]}"

# A Kokkos is suitable when its installed KokkosCore_config.h enables OpenMP, CUDA or HIP
# (PLUNGE_BACKEND=cuda: CUDA).
kokkos_ok() {
  local prefix=$1 cfg
  for cfg in "$prefix"/include/KokkosCore_config.h "$prefix"/include/kokkos/KokkosCore_config.h; do
    [ -f "$cfg" ] && grep -Eq "#define KOKKOS_ENABLE_($KOKKOS_BACKENDS)" "$cfg" && return 0
  done
  return 1
}

user_root=${PLUNGE_KOKKOS_ROOT:-${Kokkos_ROOT:-}}
if [ -n "$user_root" ]; then
  kokkos_ok "$user_root" || { log "Kokkos at $user_root has no ${KOKKOS_BACKENDS//|//} backend"; exit 1; }
  log "using the user's Kokkos at $user_root"
  echo "KOKKOS_ROOT=$user_root"; exit 0
fi

stamp="$KOKKOS_PREFIX_DEFAULT/.plunge-complete"
if [ -f "$stamp" ] && kokkos_ok "$KOKKOS_PREFIX_DEFAULT" &&
   { [ "$BACKEND" != cuda ] || diff -q <(tail -n +2 "$stamp") <(stamp_text x | tail -n +2) >/dev/null; }; then
  log "reusing Kokkos in $KOKKOS_PREFIX_DEFAULT"
  echo "KOKKOS_ROOT=$KOKKOS_PREFIX_DEFAULT"; exit 0
fi

for sys_prefix in /usr/local /opt/kokkos /usr; do
  if kokkos_ok "$sys_prefix"; then
    log "using the Kokkos installed in $sys_prefix"
    echo "KOKKOS_ROOT=$sys_prefix"; exit 0
  fi
done

log "no Kokkos with ${KOKKOS_BACKENDS%%|*} found: building it from the source of Debian's trilinos package"
[ "$(id -u)" = 0 ] || { log "building Kokkos needs root for apt-get source's deb-src line"; exit 1; }
src_list=/etc/apt/sources.list.d/plunge-deb-src.sources
if ! grep -rqs '^Types:.*deb-src' /etc/apt/sources.list.d/ && ! grep -qs '^deb-src' /etc/apt/sources.list; then
  cat > "$src_list" <<'SRC'
Types: deb-src
URIs: http://deb.debian.org/debian
Suites: bookworm
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg
SRC
  apt-get update -qq >&2
fi
work=$(mktemp -d "$CACHE_DIR.src.XXXX" 2>/dev/null || { mkdir -p "$(dirname "$CACHE_DIR")"; mktemp -d "$CACHE_DIR.src.XXXX"; })
trap 'rm -rf "$work"' EXIT
( cd "$work" && apt-get source --download-only -qq trilinos >&2 )
tarball=$(ls "$work"/trilinos_*.orig.tar.* | head -n 1)
log "extracting packages/kokkos from $(basename "$tarball")"
tar -xf "$tarball" -C "$work" --wildcards '*/packages/kokkos/*'
ksrc=$(find "$work" -maxdepth 3 -type d -path '*/packages/kokkos' | head -n 1)
if [ "$BACKEND" = cuda ]; then
  # Kokkos 3.4.1 predates CUDA 13; each patch says which error it fixes.
  for p in "${CUDA13_PATCHES[@]}"; do
    log "patching Kokkos: $(basename "$p")"
    patch -d "$ksrc" -p1 --forward --quiet < "$p" >&2
  done
  # nvcc_wrapper compiles Kokkos; the installed config then sends only the translation units
  # that use Kokkos through it (kokkos_launch_compiler), so host-only code stays with g++.
  # CUDA_LAMBDA: KOKKOS_LAMBDA needs nvcc's extended lambdas.
  backend_flags=(-DCMAKE_CXX_COMPILER="$ksrc/bin/nvcc_wrapper" -DKokkos_ENABLE_CUDA=ON
                 -DKokkos_ENABLE_CUDA_LAMBDA=ON -DKokkos_ARCH_AMPERE80=ON)
else
  backend_flags=(-DKokkos_ENABLE_OPENMP=ON)
fi
cmake -S "$ksrc" -B "$work/build" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_INSTALL_PREFIX="$KOKKOS_PREFIX_DEFAULT" "${backend_flags[@]}" -DKokkos_ENABLE_SERIAL=ON \
  -DKokkos_ENABLE_TESTS=OFF -DKokkos_ENABLE_EXAMPLES=OFF -DBUILD_SHARED_LIBS=OFF \
  -DCMAKE_POSITION_INDEPENDENT_CODE=ON -DKokkos_CXX_STANDARD=17 -DCMAKE_CXX_STANDARD=17 >&2
cmake --build "$work/build" -j"$(nproc)" >&2
# Kokkos' CMake config records its install prefix, so it is installed in place; the stamp
# written last marks a complete install, so an interrupted build is never taken as one.
rm -rf "$KOKKOS_PREFIX_DEFAULT"
cmake --install "$work/build" >&2
kokkos_ok "$KOKKOS_PREFIX_DEFAULT" || { log "built Kokkos lacks ${KOKKOS_BACKENDS%%|*}"; exit 1; }
stamp_text "$(basename "$tarball")" > "$stamp"
log "Kokkos installed in $KOKKOS_PREFIX_DEFAULT"
echo "KOKKOS_ROOT=$KOKKOS_PREFIX_DEFAULT"
