#!/usr/bin/env python3
"""CPU cost per `update` of every roll estimator, robust to a shared machine.

Usage: tools/update_rounds.py BENCH_BINARY [ROUNDS] [N]

BENCH_BINARY is the criterion binary of `cargo bench -p leanest-core --bench
update --no-run` (it prints the path). Every estimator runs N updates once
per round in the binary's fixed-count mode (`UPDATE_ONLY=NAME UPDATE_N=N`),
timed by `perf stat -e task-clock` (CPU time, which other processes distort
less than wall time) minus a run of 0 updates (building the stream). The
ratio to the yardstick (the `ahrs` crate's Madgwick step) is taken within
each round, so a machine that slows down for a minute slows both. Prints a
markdown table of medians with the range over rounds. NAMES="a b" picks
estimators.
"""
import os
import statistics as st
import subprocess
import sys

YARDSTICK = "ahrs-crate-madgwick-no-euler"
ALL = (
    f"{YARDSTICK} ahrs-crate-madgwick madgwick mahony fusion naive "
    "speed-steady speed gyro blend"
)


def cpu_ns(binary, name, n):
    env = dict(os.environ, UPDATE_ONLY=name, UPDATE_N=str(n))
    r = subprocess.run(
        ["perf", "stat", "-x,", "-e", "task-clock", binary],
        env=env,
        capture_output=True,
        text=True,
    )
    if r.returncode != 0:
        sys.exit(f"{binary} {name}: exit {r.returncode}\n{r.stderr}")
    for line in r.stderr.splitlines():
        if "task-clock" in line:
            return float(line.split(",")[0]) * 1e6  # ms -> ns
    sys.exit(f"no task-clock in perf output:\n{r.stderr}")


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    binary = sys.argv[1]
    rounds = int(sys.argv[2]) if len(sys.argv) > 2 else 7
    n = int(sys.argv[3]) if len(sys.argv) > 3 else 10_000_000
    names = os.environ.get("NAMES", ALL).split()
    if YARDSTICK not in names:
        names.insert(0, YARDSTICK)
    ns = {m: [] for m in names}
    for r in range(rounds):
        for m in names:
            ns[m].append((cpu_ns(binary, m, n) - cpu_ns(binary, m, 0)) / n)
        print(f"round {r + 1}/{rounds} done", file=sys.stderr)
    print("| estimator | ns/sample, median (range) | vs yardstick, median (range) |")
    print("|---|---:|---:|")
    for m in names:
        q = [a / b for a, b in zip(ns[m], ns[YARDSTICK])]
        print(
            f"| {m} | {st.median(ns[m]):.0f} ({min(ns[m]):.0f}-{max(ns[m]):.0f}) "
            f"| {st.median(q):.2f} ({min(q):.2f}-{max(q):.2f}) |"
        )


if __name__ == "__main__":
    main()
