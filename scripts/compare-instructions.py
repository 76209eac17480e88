#!/usr/bin/env python3
"""Compares a run of the instruction-count benchmarks with the committed counts.

RUN is gungraun's output with --output-format=json: one summary per line. COMMITTED maps
each benchmark (`module::group::function id`) to its instruction count. Exits with 1 where a
count rose by more than 5% or a committed benchmark did not run; --bless writes this run's
counts to COMMITTED instead.
"""

import argparse
import json
import sys

LIMIT = 0.05


def instructions(summary):
    """The callgrind instruction count (Ir) of one benchmark's summary."""
    for profile in summary["profiles"]:
        if profile["tool"] != "Callgrind":
            continue
        # `new` is this run's value (`old` the previous run's, where gungraun kept one).
        return int(profile["data"]["total"]["metrics"]["Ir"]["values"]["new"])
    raise KeyError(f"no callgrind profile in {summary['module_path']}")


def read_run(path):
    counts = {}
    with open(path, encoding="utf-8") as lines:
        for line in lines:
            line = line.strip()
            if not line.startswith("{"):
                continue
            summary = json.loads(line)
            name = summary["module_path"]
            if summary.get("id"):
                name += " " + summary["id"]
            counts[name] = instructions(summary)
    return counts


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("committed", help="the committed counts (JSON)")
    parser.add_argument("run", help="gungraun's --output-format=json output")
    parser.add_argument("--bless", action="store_true", help="write this run's counts to COMMITTED")
    args = parser.parse_args()
    committed_path, run_path, bless = args.committed, args.run, args.bless
    run = read_run(run_path)
    if not run:
        sys.exit(f"{run_path}: no benchmark summaries")
    if bless:
        with open(committed_path, "w", encoding="utf-8") as out:
            json.dump(dict(sorted(run.items())), out, indent=2)
            out.write("\n")
        print(f"wrote {len(run)} counts to {committed_path}")
        return
    with open(committed_path, encoding="utf-8") as committed_file:
        committed = json.load(committed_file)
    failures = []
    width = max(map(len, committed | run))
    print(f"{'benchmark':<{width}} {'committed':>14} {'this run':>14} {'change':>8}")
    for name in sorted(committed | run):
        before, now = committed.get(name), run.get(name)
        if now is None:
            failures.append(f"{name}: did not run")
            print(f"{name:<{width}} {before:>14} {'-':>14}")
            continue
        if before is None:
            print(f"{name:<{width}} {'-':>14} {now:>14}   (new)")
            continue
        change = now / before - 1.0
        print(f"{name:<{width}} {before:>14} {now:>14} {change:>+8.2%}")
        if change > LIMIT:
            failures.append(f"{name}: {before} -> {now} instructions ({change:+.2%})")
    if failures:
        print(f"instruction counts rose by more than {LIMIT:.0%}:", *failures, sep="\n  ", file=sys.stderr)
        sys.exit(1)
    print(f"instructions: {len(run)} counts within {LIMIT:.0%} of {committed_path}")


if __name__ == "__main__":
    main()
