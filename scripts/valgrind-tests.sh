#!/usr/bin/env bash
# Miri's stand-in (no nightly component can be fetched here): the C ABI's unit tests and the
# SIMD suites `simd_levels`, `bsdf_levels` and `tangent_levels` under valgrind memcheck. The
# binaries are those of `cargo test --workspace`, found in its build messages, so the core
# crate is not compiled again for another selection of packages. Each runs in its package's
# folder, as cargo runs it.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
memcheck=(valgrind -q --error-exitcode=3 --leak-check=full --show-possibly-lost=no --errors-for-leak-kinds=definite)
wanted='aniso-capi:lib simd_levels bsdf_levels tangent_levels'
list=$(cargo test --workspace --no-run --message-format=json 2>/dev/null | WANTED="$wanted" python3 -c '
import json, os, sys
wanted = os.environ["WANTED"].split()
found = {}
for line in sys.stdin:
    message = json.loads(line)
    if message.get("reason") != "compiler-artifact" or not message.get("executable"):
        continue
    target = message["target"]
    package = os.path.dirname(message["manifest_path"])
    name = os.path.basename(package) + ":lib" if "test" not in target["kind"] else target["name"]
    if name in wanted:
        found[name] = package + "\t" + message["executable"]
missing = [name for name in wanted if name not in found]
if missing:
    sys.exit("valgrind-tests: no test binary for " + ", ".join(missing))
print("\n".join(found[name] for name in wanted))
')
while IFS=$'\t' read -r package executable; do
  echo "valgrind: $(basename "$executable")"
  (cd "$package" && "${memcheck[@]}" "$executable" -q)
done <<<"$list"
