#!/usr/bin/env bash
# The C++ host against `aniso render`: the host runs once under ASan+UBSan and valgrind
# (run.sh), then its images are compared with the Rust renderer's, and so are the highlight
# centres both print.
#
# Image tolerance: mean <= 0.5/255, <= 1% of pixels off by more than 2/255, and no channel off
# by more than 8/255. Both trace the same file's tessellation and camera with the same float
# operations; only the tangent's length (unit from the C ABI, raw in Rust) and libm's last
# bits differ, so pixels move by rounding only. Highlight centres: within 0.2 degrees.
#
# Path tracing: the host's `--integrator path` and `aniso render --integrator path` draw
# different random numbers (SplitMix64 in C++, ChaCha8 in Rust), so they are compared
# statistically: in every 16x16 tile and channel the means differ by at most 4 combined
# standard errors (each estimated from the pixels' sample variances).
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

size=64
spp=64
for model in microfacet ohira; do
  build/cpp_host/release/cpp_host --scene scenes/default.scene --model "$model" --integrator path --spp $spp \
    --width $size --height $size --out "out/cpp_host_${model}_path.png" --tile-stats "build/cpp_host_${model}_tiles.txt" >/dev/null
done
cargo run --release -q -p aniso-cli -- render --integrator path --width $size --height $size --spp $spp --out build/path_check >/dev/null
for model in microfacet ohira; do
  paste -d ' ' "build/path_check/cylinder_${model}_path_tiles.txt" "build/cpp_host_${model}_tiles.txt" | awk -v m="$model" '
    { for (k = 0; k < 3; k++) {
        d = $(3 + k) - $(11 + k); if (d < 0) d = -d
        bound = 4 * sqrt($(6 + k) ^ 2 + $(14 + k) ^ 2)
        if (d > bound) { printf "cpp_host check: %s path tile (%s, %s) channel %d: rust %s, host %s, 4 SE %g\n", m, $1, $2, k, $(3 + k), $(11 + k), bound > "/dev/stderr"; bad = 1 }
        if (d / bound > worst) worst = d / bound } n++ }
    END { if (bad || n == 0) exit 1; printf "path tracing %s: %d tiles agree with aniso render (largest difference %.2f of 4 SE)\n", m, n, worst }'
done
