#!/usr/bin/env bash
# Builds and runs the C tests of libaniso: the smoke test against the shared and the static
# library and under ASan+UBSan, the README's C and C++ quick starts, the header as C11 and
# C++17, the exported symbols against the header, the soname, and the installed pkg-config
# and CMake packages.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
build="$root/build/ffi"
lib="$root/target/release"
mkdir -p "$build"

# Install into a build-local prefix first: the tests link the installed layout (soname links).
prefix="$build/prefix"
rm -rf "$prefix" "$build/cmake_consumer"
scripts/install.sh "$prefix" >/dev/null

cflags=(-std=c99 -Wall -Wextra -Wpedantic -Werror -I include)
cc "${cflags[@]}" ffi_tests/c/smoke.c -o "$build/smoke_shared" -L"$prefix/lib" -laniso -Wl,-rpath,"$prefix/lib" -lm
cc "${cflags[@]}" ffi_tests/c/smoke.c -o "$build/smoke_static" "$prefix/lib/libaniso.a" -lm -lpthread -ldl
cc "${cflags[@]}" -g -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer \
  ffi_tests/c/smoke.c -o "$build/smoke_asan" -L"$prefix/lib" -laniso -Wl,-rpath,"$prefix/lib" -lm
for variant in shared static asan; do
  printf 'smoke (%s): ' "$variant"
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    "$build/smoke_$variant"
done
# The README's C quick start, as C11 against the installed package.
cc -std=c11 -Wall -Wextra -Wpedantic -Werror -I"$prefix/include" ffi_tests/c/quickstart.c -o "$build/quickstart" \
  -L"$prefix/lib" -laniso -Wl,-rpath,"$prefix/lib"
printf 'quickstart: '; "$build/quickstart" | tail -n 1
# A SIMD level this CPU cannot run, and an unknown one: ANISO_STATUS_UNSUPPORTED.
foreign=neon; [ "$(uname -m)" = x86_64 ] || foreign=avx2
for value in bogus "$foreign"; do
  printf 'smoke (ANISO_SIMD=%s): ' "$value"
  ANISO_SIMD=$value "$build/smoke_asan" unsupported
done

# Valgrind memcheck once: zero errors, zero definite or indirect leaks.
memcheck=(valgrind -q --error-exitcode=3 --leak-check=full --show-possibly-lost=no --errors-for-leak-kinds=definite,indirect)
printf 'smoke (valgrind): '
"${memcheck[@]}" "$build/smoke_shared"

# Concurrency: every evaluation entry point from many threads at once against a
# single-threaded run, with materials created and freed meanwhile; plain, under ASan+UBSan
# (leaks included), ThreadSanitizer and valgrind.
link=(-L"$prefix/lib" -laniso -Wl,-rpath,"$prefix/lib" -lm -lpthread)
cc "${cflags[@]}" ffi_tests/c/stress.c -o "$build/stress" "${link[@]}"
cc "${cflags[@]}" -g -fsanitize=address,undefined -fno-sanitize-recover=all ffi_tests/c/stress.c -o "$build/stress_asan" "${link[@]}"
cc "${cflags[@]}" -g -fsanitize=thread ffi_tests/c/stress.c -o "$build/stress_tsan" "${link[@]}"
"$build/stress" 8 1500
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 "$build/stress_asan" 8 1000
TSAN_OPTIONS=halt_on_error=1 "$build/stress_tsan" 8 1000
"${memcheck[@]}" "$build/stress" 4 500 3

# The header alone compiles as C11 and as C++17.
cc -std=c11 -Wall -Wextra -Wpedantic -Werror -fsyntax-only -x c include/aniso.h
c++ -std=c++17 -Wall -Wextra -Wpedantic -Werror -fsyntax-only -x c++ include/aniso.h
echo "header: compiles as C11 and C++17"

# Every exported function is declared, and every declared function is exported.
exported=$(nm -D --defined-only "$lib/libaniso.so" | awk '$2 == "T" && $3 ~ /^aniso_/ {print $3}' | sort -u)
declared=$(grep -oE '\baniso_[a-z0-9_]+\(' include/aniso.h | tr -d '(' | sort -u)
if [ "$exported" != "$declared" ]; then
  echo "exported symbols and header declarations differ:" >&2
  diff <(echo "$exported") <(echo "$declared") >&2 || true
  exit 1
fi
echo "symbols: $(echo "$exported" | wc -l) exported, all declared"
# No SIMD intrinsic is called out of line: lane code that a closure or an iterator adaptor
# holds compiles without the level's target features, and its every lane operation becomes
# a call (ARCHITECTURE.md). (The CPU feature probe's `xgetbv` is a call by design.)
outlined=$(objdump -d --no-show-raw-insn -C "$lib/libaniso.so" \
  | awk '/^[0-9a-f]+ <.*>:$/ { fn = $0 } /call.*<core::core_arch::/ && !/xsave::_xgetbv/ { calls[fn]++ } END { for (f in calls) print calls[f], f }')
if [ -n "$outlined" ]; then
  echo "lane operations called out of line (calls, caller):" >&2
  echo "$outlined" | sort -rn | head -n 20 >&2
  exit 1
fi
echo "inlining: no SIMD intrinsic called out of line"
abi=$(sed -n 's/^#define ANISO_ABI_VERSION \([0-9]*\)$/\1/p' include/aniso.h)
readelf -d "$lib/libaniso.so" | grep -q "Library soname: \[libaniso.so.$abi\]"
echo "soname: libaniso.so.$abi"

# Packaging: consume the installed prefix with pkg-config and CMake.
PKG_CONFIG_PATH="$prefix/lib/pkgconfig" cc -std=c99 -Wall -Werror ffi_tests/cmake_consumer/main.c -o "$build/pkgconfig_consumer" \
  $(PKG_CONFIG_PATH="$prefix/lib/pkgconfig" pkg-config --cflags --libs aniso) -Wl,-rpath,"$prefix/lib"
"$build/pkgconfig_consumer"
cmake -S ffi_tests/cmake_consumer -B "$build/cmake_consumer" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build/cmake_consumer" >/dev/null
"$build/cmake_consumer/consumer_shared"
"$build/cmake_consumer/consumer_static"
"$build/cmake_consumer/cpp/quickstart_cpp"
echo "ffi tests: all passed"
