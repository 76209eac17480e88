#!/usr/bin/env bash
# Builds the C++ Embree host against the installed aniso package (a build-local prefix) and
# renders the default cylinder with both models into out/cpp_host_<model>.png, linked and as a
# dlopen() plugin. With ANISO_SANITIZE=1 it also builds and runs an ASan+UBSan build once.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
cd "$root"
build="$root/build/cpp_host"
prefix="$build/prefix"
embree=$(scripts/provision-embree.sh)
scripts/install.sh "$prefix" >/dev/null
mkdir -p out

configure() { # folder, extra cmake options...
  local dir=$1
  shift
  cmake -S ffi_tests/cpp_host -B "$dir" -DCMAKE_PREFIX_PATH="$prefix" -DEMBREE_DIR="$embree" "$@" >/dev/null
  cmake --build "$dir" -j 2 >/dev/null
}

configure "$build/release"
for model in microfacet ohira; do
  "$build/release/cpp_host" --scene scenes/default.scene --model "$model" --out "out/cpp_host_$model.png"
done
"$build/release/cpp_host_plugin" --plugin "$prefix/lib/libaniso.so" --scene scenes/default.scene --model microfacet \
  --out "$build/cpp_host_plugin_microfacet.png"
cmp "$build/cpp_host_plugin_microfacet.png" out/cpp_host_microfacet.png
echo "cpp_host: the plugin build gives the same image as the linked build"

if [ "${ANISO_SANITIZE:-0}" = 1 ]; then
  # Valgrind memcheck once on the release host (Embree runs its AVX2 code under valgrind).
  valgrind -q --error-exitcode=3 --leak-check=full --show-possibly-lost=no --errors-for-leak-kinds=definite \
    "$build/release/cpp_host" --scene scenes/default.scene --model microfacet --width 48 --height 48 \
    --threads 2 --out "$build/valgrind_cpp_host.png" | sed 's/^/  valgrind: /'
  configure "$build/sanitize" -DANISO_SANITIZE=ON -DCMAKE_BUILD_TYPE=Debug
  # Leak checking covers the host; Embree's TBB keeps worker state until exit, reported as
  # reachable, so only definite leaks fail.
  for host in cpp_host cpp_host_plugin; do
    ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
      "$build/sanitize/$host" --plugin "$([ $host = cpp_host_plugin ] && echo "$prefix/lib/libaniso.so")" \
      --scene scenes/default.scene --model ohira --width 96 --height 96 --out "$build/sanitize_$host.png" 2>&1 | sed 's/^/  asan: /' || exit 1
  done
  # The path integrator once under ASan+UBSan (through the C ABI's BSDF batches), in the studio
  # read from an EXR file.
  aniso=$(scripts/release-build.sh)
  "$aniso" environment --out "$build/studio.exr" >/dev/null
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    "$build/sanitize/cpp_host" --scene scenes/default.scene --model microfacet --integrator path --spp 2 \
    --env "$build/studio.exr" \
    --width 32 --height 32 --out "$build/sanitize_cpp_host_path.png" 2>&1 | sed 's/^/  asan: /' || exit 1
fi
