#!/usr/bin/env bash
# The suite's speed goal (docs/suite.md, "Speed"): the same cases as a shell loop of
# `shadelab compare` (one process per case, as a CI job scripts it) and as `shadelab suite run`
# (long-lived workers), with the same binary, each timed ROUNDS times in alternation; prints the
# medians and their ratios.
# Usage: measure_suite_speed.sh SHADELAB_BINARY SUITE [ROUNDS=3]
set -eu
shadelab=$(realpath "$1")
suite=$2
rounds=${3:-3}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# Each case as its compare command (the suite prints them), run one after another.
"$shadelab" suite list "$suite" --commands | sed "s|^shadelab |\"\$shadelab\" |" >"$work/loop.sh"
cases=$(grep -c . "$work/loop.sh")
now() { date +%s.%N; }
elapsed() { awk -v a="$1" -v b="$(now)" 'BEGIN {printf "%.3f\n", b - a}'; }
median() { sort -g | awk '{v[NR] = $1} END {print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2}'; }
: >"$work/loop.times"; : >"$work/j1.times"; : >"$work/j2.times"
for round in $(seq "$rounds"); do
    start=$(now)
    failed=0
    while IFS= read -r line; do
        eval "$line" >/dev/null 2>&1 || failed=$((failed + 1))
    done <"$work/loop.sh"
    elapsed "$start" >>"$work/loop.times"
    for jobs in 1 2; do
        rm -rf "$work/out"
        start=$(now)
        "$shadelab" suite run "$suite" --out "$work/out" --jobs "$jobs" >/dev/null || true
        elapsed "$start" >>"$work/j$jobs.times"
    done
    echo "round $round: loop $(tail -1 "$work/loop.times") s ($failed of $cases compares exited non-zero), suite -j 1 $(tail -1 "$work/j1.times") s, -j 2 $(tail -1 "$work/j2.times") s" >&2
done
loop=$(median <"$work/loop.times")
j1=$(median <"$work/j1.times")
j2=$(median <"$work/j2.times")
echo "$cases cases, medians of $rounds rounds on $(nproc) hardware threads:"
awk -v loop="$loop" -v j1="$j1" -v j2="$j2" -v n="$cases" 'BEGIN {
    printf "  shell loop of compare  %8.2f s  (%.1f ms a case)\n", loop, loop * 1000 / n
    printf "  suite run --jobs 1     %8.2f s  %6.1fx faster\n", j1, loop / j1
    printf "  suite run --jobs 2     %8.2f s  %6.1fx faster\n", j2, loop / j2
}'
