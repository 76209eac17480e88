#!/usr/bin/env bash
# Runs every fuzz target for FUZZ_SECONDS (default 60) with libFuzzer through cargo-fuzz,
# growing fuzz/corpus/<target>; a crash is copied to fuzz/regressions/<target>, which
# `cargo test -p aniso-fuzz` replays from then on.
#
# cargo-fuzz needs nightly features (-Zsanitizer); no nightly toolchain can be fetched here,
# so RUSTC_BOOTSTRAP=1 lets the installed stable toolchain build the fuzz targets (only them).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root/fuzz"
seconds=${FUZZ_SECONDS:-60}
command -v cargo-fuzz >/dev/null || cargo install cargo-fuzz --locked --version 0.13.1
export RUSTC_BOOTSTRAP=1
targets=${FUZZ_TARGETS:-"capi_models capi_shade capi_tangents capi_bsdf capi_registry core_levels scene_file cli_args"}
for target in $targets; do
  # A target that does not build is a build failure, never a crash: nothing is saved.
  if ! cargo fuzz build "$target" >"build-$target.log" 2>&1; then
    grep -E -A12 '^error' "build-$target.log" | head -60 >&2 || tail -40 "build-$target.log" >&2
    echo "fuzz: $target did not build (full log: fuzz/build-$target.log)" >&2
    exit 1
  fi
  mkdir -p "corpus/$target" "regressions/$target"
  echo "== fuzz $target for ${seconds}s"
  artifacts="artifacts/$target"
  rm -rf "$artifacts"
  if ! cargo fuzz run "$target" "corpus/$target" -- -max_total_time="$seconds" -max_len=4096 \
       -print_final_stats=1 2>"artifacts-$target.log"; then
    tail -40 "artifacts-$target.log"
    if compgen -G "$artifacts/*" >/dev/null; then
      cp "$artifacts"/* "regressions/$target/"
      echo "fuzz: $target found a crash, saved in fuzz/regressions/$target" >&2
    else
      echo "fuzz: $target failed without leaving a crash input (see fuzz/artifacts-$target.log)" >&2
    fi
    exit 1
  fi
  grep -E "stat::number_of_executed_units|stat::peak_rss_mb|cov: " "artifacts-$target.log" | tail -3
done
