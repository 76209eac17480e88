#!/usr/bin/env bash
# Installs libaniso, its header, the GLSL shader, pkg-config file and CMake package into PREFIX.
# Usage: scripts/install.sh PREFIX   (builds the release libraries first)
set -euo pipefail
prefix=$(realpath -m "${1:?usage: install.sh PREFIX}")
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
scripts/release-build.sh >/dev/null
version=$(cargo pkgid -p aniso-capi | sed 's/.*[@#]//')
abi=$(sed -n 's/^#define ANISO_ABI_VERSION \([0-9]*\)$/\1/p' include/aniso.h)
lib="$root/target/release"
mkdir -p "$prefix/lib/pkgconfig" "$prefix/lib/cmake/aniso" "$prefix/include"
install -m 0755 "$lib/libaniso.so" "$prefix/lib/libaniso.so.$version"
ln -sf "libaniso.so.$version" "$prefix/lib/libaniso.so.$abi"
ln -sf "libaniso.so.$abi" "$prefix/lib/libaniso.so"
install -m 0644 "$lib/libaniso.a" "$prefix/lib/libaniso.a"
install -m 0644 include/aniso.h "$prefix/include/aniso.h"
install -m 0644 include/aniso.glsl "$prefix/include/aniso.glsl"
sed -e "s|@PREFIX@|$prefix|g" -e "s|@VERSION@|$version|g" crates/aniso-capi/pkg/aniso.pc.in >"$prefix/lib/pkgconfig/aniso.pc"
sed -e "s|@VERSION@|$version|g" -e "s|@ABI@|$abi|g" crates/aniso-capi/pkg/anisoConfig.cmake.in >"$prefix/lib/cmake/aniso/anisoConfig.cmake"
cmake -DVERSION="$version" -DOUT="$prefix/lib/cmake/aniso/anisoConfigVersion.cmake" -P scripts/write-cmake-version.cmake
echo "installed aniso $version (ABI $abi) into $prefix"
