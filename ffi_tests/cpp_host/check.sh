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
# Path tracing: the host's `--integrator path` draws exactly the random numbers of `aniso render
# --integrator path` (the same counter-based SplitMix64, the same dimensions in the same order),
# so the two images must pass the direct comparison's rule above; as a second, statistical
# test, in every 16x16 tile and channel the means differ by at most 4 combined standard errors
# (each estimated from the pixels' sample variances). The same for an environment file, and
# the host's EXR reader must reproduce the built-in studio exactly.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
cd "$root"
mkdir -p build
aniso=$(scripts/release-build.sh)
ANISO_SANITIZE=1 ffi_tests/cpp_host/run.sh | tee build/cpp_host.log
"$aniso" render --out out | tee build/aniso_render.log
# `highlight MODEL: top=T side=S ...` -> "T S"
centres() { sed -n "s/^highlight $2: top=\([0-9.]*\) side=\([0-9.]*\).*/\1 \2/p" "$1" | head -n 1; }
for model in microfacet ohira; do
  "$aniso" compare --max-diff 8 out/cylinder_$model.png out/cpp_host_$model.png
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
# agree TILES_RUST TILES_HOST LABEL: every tile's channel means within 4 combined standard errors.
agree() {
  paste -d ' ' "$1" "$2" | awk -v m="$3" '
    { for (k = 0; k < 3; k++) {
        d = $(3 + k) - $(11 + k); if (d < 0) d = -d
        bound = 4 * sqrt($(6 + k) ^ 2 + $(14 + k) ^ 2)
        if (d > bound) { printf "cpp_host check: %s path tile (%s, %s) channel %d: rust %s, host %s, 4 SE %g\n", m, $1, $2, k, $(3 + k), $(11 + k), bound > "/dev/stderr"; bad = 1 }
        if (d / bound > worst) worst = d / bound } n++ }
    END { if (bad || n == 0) exit 1; printf "path tracing %s: %d tiles agree with aniso render (largest difference %.2f of 4 SE)\n", m, n, worst }'
}
host_path() { # model env out tiles [options]
  build/cpp_host/release/cpp_host --scene scenes/default.scene --model "$1" --integrator path --spp $spp \
    --width $size --height $size --env "$2" --out "$3" --tile-stats "$4" "${@:5}" >/dev/null
}
for model in microfacet ohira; do
  host_path "$model" studio "out/cpp_host_${model}_path.png" "build/cpp_host_${model}_tiles.txt"
done
"$aniso" render --integrator path --width $size --height $size --spp $spp --out build/path_check >/dev/null
for model in microfacet ohira; do
  "$aniso" compare --max-diff 8 "build/path_check/cylinder_${model}_path.png" \
    "out/cpp_host_${model}_path.png"
  agree "build/path_check/cylinder_${model}_path_tiles.txt" "build/cpp_host_${model}_tiles.txt" "$model"
done

# The BSDF's flags: the energy-compensated Takagi and GGX, and Takagi's D cos sampler, against
# `aniso render` with the same options.
host_path microfacet studio out/cpp_host_microfacet_compensated_path.png build/cpp_host_compensated_tiles.txt \
  --energy-compensation
"$aniso" render --integrator path --model microfacet --energy-compensation --width $size --height $size \
  --spp $spp --out build/path_check_compensated >/dev/null
"$aniso" compare --max-diff 8 build/path_check_compensated/cylinder_microfacet_path.png \
  out/cpp_host_microfacet_compensated_path.png
agree build/path_check_compensated/cylinder_microfacet_path_tiles.txt build/cpp_host_compensated_tiles.txt \
  "microfacet (--energy-compensation)"
host_path microfacet studio build/cpp_host_distribution.png build/cpp_host_distribution_tiles.txt \
  --facet-sampling distribution
"$aniso" render --integrator path --model microfacet --facet-sampling distribution --width $size --height $size \
  --spp $spp --out build/path_check_distribution >/dev/null
"$aniso" compare --max-diff 8 build/path_check_distribution/cylinder_microfacet_path.png build/cpp_host_distribution.png
agree build/path_check_distribution/cylinder_microfacet_path_tiles.txt build/cpp_host_distribution_tiles.txt \
  "microfacet (--facet-sampling distribution)"

# GGX, a BSDF only: the host's path tracer against `aniso render --model ggx`, linked and as a
# plugin; the direct integrator must refuse it. `takagi`, the registry's name of the model whose
# alias and label are `microfacet`, must give the microfacet image.
host_path ggx studio out/cpp_host_ggx_path.png build/cpp_host_ggx_tiles.txt
"$aniso" render --integrator path --model ggx --width $size --height $size --spp $spp \
  --out build/path_check_ggx >/dev/null
"$aniso" compare --max-diff 8 build/path_check_ggx/cylinder_ggx_path.png \
  out/cpp_host_ggx_path.png
agree build/path_check_ggx/cylinder_ggx_path_tiles.txt build/cpp_host_ggx_tiles.txt ggx
build/cpp_host/release/cpp_host_plugin --plugin build/cpp_host/prefix/lib/libaniso.so --model ggx --integrator path \
  --spp $spp --width $size --height $size --out build/cpp_host_plugin_ggx.png >/dev/null
cmp build/cpp_host_plugin_ggx.png out/cpp_host_ggx_path.png
echo "cpp_host: the plugin build gives the same GGX image as the linked build"
if build/cpp_host/release/cpp_host --model ggx --out build/none.png 2>build/ggx_error.txt; then
  echo "cpp_host check: --model ggx with the direct integrator did not fail" >&2; exit 1
fi
grep -q "ggx has no local shading" build/ggx_error.txt
# A plugin table older than the registry (0.2's struct_size) must be refused with a message.
prefix=build/cpp_host/prefix
cc -shared -fPIC -Wall -Wextra -Werror -I$prefix/include -DLIBANISO="\"$root/$prefix/lib/libaniso.so\"" \
  ffi_tests/cpp_host/old_table_plugin.c -o build/old_table_plugin.so -ldl
if build/cpp_host/release/cpp_host_plugin --plugin build/old_table_plugin.so --out build/none.png 2>build/old_table.txt; then
  echo "cpp_host check: a plugin table without the model registry was accepted" >&2; exit 1
fi
grep -q "lacks the model registry's entries" build/old_table.txt
echo "cpp_host: the plugin host refuses a table without the model registry ($(cat build/old_table.txt))"
build/cpp_host/release/cpp_host --scene scenes/default.scene --model takagi --out build/cpp_host_takagi.png >/dev/null
cmp build/cpp_host_takagi.png out/cpp_host_microfacet.png
echo "cpp_host: --model takagi gives the image of --model microfacet; --model ggx needs --integrator path"

# Environment files: the studio written by `aniso environment` as OpenEXR (float) must give the
# host exactly its built-in studio's image; as Radiance .hdr (8-bit mantissas), both renderers
# read the same file and must agree.
"$aniso" environment --out build/studio.exr >/dev/null
"$aniso" environment --out build/studio.hdr >/dev/null
host_path microfacet build/studio.exr build/cpp_host_exr.png build/cpp_host_exr_tiles.txt
cmp build/cpp_host_exr_tiles.txt build/cpp_host_microfacet_tiles.txt
echo "cpp_host: --env studio.exr gives the image of --env studio"
host_path microfacet build/studio.hdr build/cpp_host_hdr.png build/cpp_host_hdr_tiles.txt
"$aniso" render --integrator path --model microfacet --width $size --height $size \
  --spp $spp --env build/studio.hdr --out build/path_check_hdr >/dev/null
"$aniso" compare --max-diff 8 build/path_check_hdr/cylinder_microfacet_path.png \
  build/cpp_host_hdr.png
agree build/path_check_hdr/cylinder_microfacet_path_tiles.txt build/cpp_host_hdr_tiles.txt "microfacet (--env studio.hdr)"
if build/cpp_host/release/cpp_host --integrator path --env build/missing.exr --out build/none.png 2>build/env_error.txt; then
  echo "cpp_host check: a missing --env file did not fail" >&2; exit 1
fi
grep -q "cannot read environment build/missing.exr" build/env_error.txt
