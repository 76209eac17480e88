#!/usr/bin/env bash
# The C++ host against `aniso render`: the host runs once under ASan+UBSan and valgrind
# (run.sh), then its images are compared with the Rust renderer's, and so are the highlight
# centres both print.
#
# Image tolerance: mean <= 0.5/255, <= 1% of pixels off by more than 2/255, and no channel off
# by more than 8/255. Both trace the same file's tessellation and camera with the same float
# operations; only the tangent's length (unit from the C ABI, raw in Rust) and libm's last
# bits differ, so pixels move by rounding only. Highlight centres: within 0.2 degrees.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
cd "$root"
mkdir -p build
ANISO_SANITIZE=1 ffi_tests/cpp_host/run.sh | tee build/cpp_host.log
cargo run --release -q -p aniso-cli -- render --out out | tee build/aniso_render.log
# `highlight MODEL: top=T side=S ...` -> "T S"
centres() { sed -n "s/^highlight $2: top=\([0-9.]*\) side=\([0-9.]*\).*/\1 \2/p" "$1" | head -n 1; }
for model in microfacet ohira; do
  cargo run --release -q -p aniso-cli -- compare --max-diff 8 out/cylinder_$model.png out/cpp_host_$model.png
  rust=$(centres build/aniso_render.log "$model")
  host=$(centres build/cpp_host.log "$model")
  [ -n "$rust" ] && [ -n "$host" ] || { echo "cpp_host check: no highlight line for $model" >&2; exit 1; }
  awk -v r="$rust" -v h="$host" -v m="$model" 'BEGIN {
    split(r, a, " "); split(h, b, " ");
    for (i = 1; i <= 2; i++) { d = a[i] - b[i]; if (d < 0) d = -d; if (d > 0.2) { printf "cpp_host check: %s centres differ: rust %s, host %s\n", m, r, h > "/dev/stderr"; exit 1 } }
    printf "highlight centres %s: rust %s, host %s (top, side; degrees)\n", m, r, h }'
done
