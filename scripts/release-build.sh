#!/usr/bin/env bash
# The release build that every make target and script shares: the C library and the `aniso`
# command in one cargo invocation, so that the core crate compiles once. (A build of one
# package alone resolves the features of shared dependencies, such as syn's for the derive
# macros, another way, and compiles the core again.) Prints the path of the `aniso` command.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
cargo build --release -q -p aniso-capi -p aniso-cli
echo "$root/target/release/aniso"
