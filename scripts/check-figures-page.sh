#!/usr/bin/env bash
# Writes a small `aniso figures`, opens its index.html in headless Chromium (installed from
# Debian when missing), checks that every image loaded (naturalWidth > 0, counted by the
# page's own script) and takes a screenshot.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
out="$root/build/figures-check"
rm -rf "$out"
if ! command -v chromium >/dev/null; then
  [ "$(id -u)" -eq 0 ] || { echo "check-figures-page: chromium is missing; install Debian's chromium" >&2; exit 1; }
  echo "check-figures-page: installing chromium"
  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium >/dev/null
fi
aniso=$(scripts/release-build.sh)
"$aniso" figures --out "$out" --size 96 --path-spp 8
profile=$(mktemp -d)
trap 'rm -rf "$profile"' EXIT
flags=(--headless --no-sandbox --disable-gpu --disable-quic --no-first-run --disable-background-networking
  --disable-component-update --disable-sync --user-data-dir="$profile" --virtual-time-budget=10000)
chromium "${flags[@]}" --dump-dom "file://$out/index.html" 2>/dev/null >"$out/dom.html"
loaded=$(sed -n 's/.*data-images-loaded="\([0-9]*\/[0-9]*\)".*/\1/p' "$out/dom.html" | head -n 1)
total=$(grep -o '<img ' "$out/index.html" | wc -l)
if [ -z "$loaded" ] || [ "$loaded" != "$total/$total" ]; then
  echo "check-figures-page: images loaded: ${loaded:-none reported}, expected $total/$total" >&2
  exit 1
fi
chromium "${flags[@]}" --window-size=1200,2400 --screenshot="$out/screenshot.png" "file://$out/index.html" 2>/dev/null >/dev/null
[ -s "$out/screenshot.png" ] || { echo "check-figures-page: no screenshot" >&2; exit 1; }
echo "figures page: $loaded images loaded in headless Chromium; screenshot $out/screenshot.png"
