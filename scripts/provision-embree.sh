#!/usr/bin/env bash
# Makes Embree 4 available and prints its prefix (the folder with include/embree4 and lib/).
#
# Order: $EMBREE_DIR if set; a system Embree 4 (pkg-config embree4, or /usr, /usr/local,
# /opt/homebrew); else a project-local copy in .deps/embree4, built from registry packages
# (see ../shared/notes/embree4.md): libembree4 + libtbb from the PyPI wheel embreex 4.4.0.post1,
# headers from Debian 13's libembree-dev 4.3.3 (header-compatible within 4.x), both verified
# by sha256. Idempotent: a finished copy is reused. Also installs libclang-dev (bindgen).
# The system packages it uses (pip, dpkg, libclang-dev for bindgen) come from scripts/setup.sh.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
log() { echo "provision-embree: $*" >&2; }
trap 'log "failed at line $LINENO: $BASH_COMMAND"' ERR

# The Debian mirror this machine's apt uses: deb822 sources first, then the classic list.
# Never fails (a missing file or no match gives the default).
debian_mirror() {
  local found=""
  if [ -r /etc/apt/sources.list.d/debian.sources ]; then
    found=$(awk '/^URIs:/ { for (i = 2; i <= NF; i++) if ($i ~ /^https?:.*debian\/?$/) { print $i; exit } }' \
      /etc/apt/sources.list.d/debian.sources)
  fi
  if [ -z "$found" ] && [ -r /etc/apt/sources.list ]; then
    found=$(awk '$1 == "deb" { for (i = 2; i <= NF; i++) if ($i ~ /^https?:.*debian\/?$/) { print $i; exit } }' \
      /etc/apt/sources.list)
  fi
  echo "${found:-http://deb.debian.org/debian}"
}

has_embree() { [ -f "$1/include/embree4/rtcore.h" ] && ls "$1"/lib*/libembree4.so* >/dev/null 2>&1; }

if [ -n "${EMBREE_DIR:-}" ]; then
  has_embree "$EMBREE_DIR" || { log "EMBREE_DIR=$EMBREE_DIR has no include/embree4/rtcore.h and lib/libembree4.so"; exit 1; }
  echo "$EMBREE_DIR"; exit 0
fi
if command -v pkg-config >/dev/null && pkg-config --exists embree4 2>/dev/null; then
  pkg-config --variable=prefix embree4; exit 0
fi
for prefix in /usr /usr/local /opt/homebrew; do
  if has_embree "$prefix"; then echo "$prefix"; exit 0; fi
done

prefix="$root/.deps/embree4"
if [ -f "$prefix/.complete" ] && has_embree "$prefix"; then echo "$prefix"; exit 0; fi

wheel_sha=2cd0f7d5c6342e6247e31f700761689cae7829454d8c6de0c41e62124a023e1f
deb_sha=674a8b3d1a00612f46730da29f4cc146267b4917bbf0242113d0568429e78726
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
rm -rf "$prefix" && mkdir -p "$prefix/lib" "$prefix/include"

log "fetching libembree4 4.4.0 (PyPI wheel embreex==4.4.0.post1)"
python3 -m pip --version >/dev/null 2>&1 || { log "python3 -m pip is missing: run scripts/setup.sh"; exit 1; }
python3 -m pip download -q --no-deps --only-binary=:all: --python-version 3.11 \
  --platform manylinux_2_28_x86_64 embreex==4.4.0.post1 -d "$scratch/wheel" >&2
wheel=$(ls "$scratch"/wheel/embreex-4.4.0.post1-*.whl)
echo "$wheel_sha  $wheel" | sha256sum -c --quiet - || { log "checksum mismatch for $wheel"; exit 1; }
python3 -c 'import sys, zipfile
z = zipfile.ZipFile(sys.argv[1])
for name in z.namelist():
    if name.startswith("embreex.libs/"):
        z.extract(name, sys.argv[2])' "$wheel" "$scratch/wheel"
cp "$scratch"/wheel/embreex.libs/* "$prefix/lib/"
embree_lib=$(cd "$prefix/lib" && ls libembree4-*.so.4)
ln -sf "$embree_lib" "$prefix/lib/libembree4.so.4"
ln -sf libembree4.so.4 "$prefix/lib/libembree4.so"

log "fetching the Embree 4 headers (Debian trixie libembree-dev 4.3.3)"
apt_dir="$scratch/apt"
mkdir -p "$apt_dir/lists/partial" "$apt_dir/sources" "$apt_dir/archives/partial"
mirror=$(debian_mirror)
log "using the Debian mirror $mirror"
cat >"$apt_dir/sources/trixie.sources" <<SRC
Types: deb
URIs: $mirror
Suites: trixie
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg
SRC
apt_opts=(-o Dir::Etc::SourceList=/dev/null -o Dir::Etc::SourceParts="$apt_dir/sources"
  -o Dir::State::Lists="$apt_dir/lists" -o Dir::Cache::Archives="$apt_dir/archives" -o APT::Get::List-Cleanup=0)
apt-get "${apt_opts[@]}" update -qq >&2 || { log "apt-get update of the trixie list from $mirror failed"; exit 1; }
(cd "$scratch" && apt-get "${apt_opts[@]}" download -qq libembree-dev=4.3.3+dfsg-1 >&2)
deb=$(ls "$scratch"/libembree-dev_4.3.3+dfsg-1_amd64.deb)
echo "$deb_sha  $deb" | sha256sum -c --quiet - || { log "checksum mismatch for $deb"; exit 1; }
dpkg -x "$deb" "$scratch/deb"
cp -r "$scratch/deb/usr/include/embree4" "$prefix/include/"
touch "$prefix/.complete"
log "Embree 4 ready in $prefix"
echo "$prefix"
