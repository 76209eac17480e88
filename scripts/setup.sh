#!/usr/bin/env bash
# Installs every system package that a target of the Makefile needs, when it is missing; does
# nothing otherwise. Each check looks for the very file, command or module that is used, never
# for a neighbour (libclang-cpp14 is not libclang).
set -euo pipefail
fail() { echo "setup: $*" >&2; exit 1; }
trap 'fail "failed at line $LINENO: $BASH_COMMAND"' ERR

arch=$(uname -m)
have_glob() { compgen -G "$1" >/dev/null; }
# bindgen (embree4-sys) loads libclang.so itself: the -dev package's unversioned link, or a
# versioned libclang-N.so.* (not libclang-cppN).
has_libclang() { have_glob '/usr/lib/llvm-*/lib/libclang.so' || have_glob "/usr/lib/$arch-linux-gnu/libclang-[0-9]*.so*"; }

need_apt=()
command -v cc >/dev/null || need_apt+=(gcc)
command -v c++ >/dev/null || need_apt+=(g++)
command -v make >/dev/null || need_apt+=(make)
command -v cmake >/dev/null || need_apt+=(cmake)
command -v pkg-config >/dev/null || need_apt+=(pkg-config)
command -v nm >/dev/null || need_apt+=(binutils)
command -v valgrind >/dev/null || need_apt+=(valgrind)
command -v unzip >/dev/null || need_apt+=(unzip)
command -v sha256sum >/dev/null || need_apt+=(coreutils)
command -v dpkg >/dev/null || need_apt+=(dpkg)
[ -f /usr/share/keyrings/debian-archive-keyring.gpg ] || need_apt+=(debian-archive-keyring)
has_libclang || need_apt+=(libclang-dev)
# gcc's sanitizer runtimes are separate packages on Debian.
if [ "$arch" = x86_64 ]; then
  have_glob '/usr/lib/gcc/x86_64-linux-gnu/*/libtsan.so' || need_apt+=(libtsan2)
  have_glob '/usr/lib/gcc/x86_64-linux-gnu/*/libasan.so' || need_apt+=(libasan8)
  have_glob '/usr/lib/gcc/x86_64-linux-gnu/*/libubsan.so' || need_apt+=(libubsan1)
fi
[ -f /usr/include/png.h ] || need_apt+=(libpng-dev)
# The C++ host reads --env files: Radiance .hdr with stb_image, OpenEXR with OpenEXR.
[ -f /usr/include/stb/stb_image.h ] || need_apt+=(libstb-dev)
[ -f /usr/include/OpenEXR/ImfInputFile.h ] || need_apt+=(libopenexr-dev)
[ -f /usr/share/fonts/truetype/dejavu/DejaVuSans.ttf ] || need_apt+=(fonts-dejavu-core)
# Python: Embree's provisioning downloads a wheel with pip; the Python package builds in a venv.
command -v python3 >/dev/null || need_apt+=(python3)
python3 -m pip --version >/dev/null 2>&1 || need_apt+=(python3-pip)
python3 -c 'import ensurepip, venv' >/dev/null 2>&1 || need_apt+=(python3-venv)
# Mitsuba 3's LLVM backend (the Python plugin's tests): Debian 12's libllvm15 miscompiles
# some of its kernels, libllvm19 works.
[ -e "/usr/lib/$arch-linux-gnu/libLLVM-19.so" ] || [ -e "/usr/lib/$arch-linux-gnu/libLLVM.so.19.1" ] || need_apt+=(libllvm19)
# The figures page is checked in headless Chromium.
command -v chromium >/dev/null || need_apt+=(chromium)
# include/aniso.glsl is compiled as GLSL 4.50 and ES 3.00 by glslang, the Khronos reference compiler.
command -v glslangValidator >/dev/null || need_apt+=(glslang-tools)

if ((${#need_apt[@]})); then
  if [ "$(id -u)" -ne 0 ]; then
    fail "missing ${need_apt[*]}; install them (as root: apt-get install ${need_apt[*]})"
  fi
  echo "setup: installing ${need_apt[*]}"
  apt-get update -qq || fail "apt-get update failed; check the apt sources and the network"
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${need_apt[@]}" >/dev/null ||
    fail "apt-get install ${need_apt[*]} failed"
fi

# Check that what was installed is really there (a package can be renamed between releases).
has_libclang || fail "libclang.so is still missing after installing libclang-dev (bindgen needs it)"
python3 -m pip --version >/dev/null 2>&1 || fail "python3 -m pip still fails after installing python3-pip"
command -v glslangValidator >/dev/null || fail "glslangValidator is still missing after installing glslang-tools"

command -v cargo >/dev/null || fail "cargo is required (install Rust with rustup)"
if ! { cargo fmt --version && cargo clippy --version; } >/dev/null 2>&1; then
  rustup component add clippy rustfmt || fail "cargo fmt and cargo clippy are missing and rustup could not add them"
fi
