#!/usr/bin/env bash
# Every snippet marked in the README (and in docs/*.md) equals the file it names, which a test
# compiles or runs. A marker is an HTML comment on the line before a fenced block:
#   <!-- snippet: crates/aniso/examples/quickstart.rs -->
#   ```rust
#   ...the whole file...
#   ```
# Fails on a difference, on a marker not followed by a fence, on a fence never closed, on a
# named file that does not exist, and when the README marks no snippet at all.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
status=0
total=0
for doc in README.md docs/*.md; do
  [ -f "$doc" ] || continue
  # One extracted file per marker: "<line of the marker> <path>" in the index.
  awk -v dir="$tmp" -v doc="$doc" '
    function fail(msg) { printf "%s:%d: %s\n", doc, marker, msg > "/dev/stderr"; bad = 1 }
    state == 0 && match($0, /^<!-- snippet: [^ ]+ -->$/) {
      path = $0; sub(/^<!-- snippet: /, "", path); sub(/ -->$/, "", path)
      marker = NR; state = 1; next
    }
    state == 1 {
      if ($0 ~ /^```/) { n++; out = dir "/" n; printf "" > out; print marker, path >> (dir "/index"); state = 2 }
      else { fail("snippet marker not followed by a fenced block"); state = 0 }
      next
    }
    state == 2 {
      if ($0 ~ /^```$/) { close(out); state = 0 } else print >> out
      next
    }
    END { if (state == 2) fail("fenced block never closed"); exit bad }
  ' "$doc" || status=1
  [ -f "$tmp/index" ] || continue
  n=0
  while read -r line path; do
    n=$((n + 1))
    total=$((total + 1))
    if [ ! -f "$path" ]; then
      echo "$doc:$line: snippet names $path, which does not exist" >&2
      status=1
    elif ! diff -u --label "$path" --label "$doc:$line" "$path" "$tmp/$n" >&2; then
      echo "$doc:$line: the snippet differs from $path (diff above)" >&2
      status=1
    fi
  done <"$tmp/index"
  rm -f "$tmp"/*
done
grep -q '^<!-- snippet: ' README.md || { echo "check-readme: README.md marks no snippet" >&2; status=1; }
[ "$status" -eq 0 ] && echo "check-readme: $total snippets equal their files"
exit "$status"
