#!/usr/bin/env bash
# The shards' balance goal (docs/suite.md, "Shards"): N shards of SUITE run side by side by GNU
# parallel, cut by the fixed-seed shuffle and by an unsharded run's durations, then merged;
# prints each round's "longest shard's summed case durations over the mean" and the medians.
# Usage: measure_shard_balance.sh SHADELAB_BINARY SUITE [SHARDS=4] [ROUNDS=5]
set -eu
shadelab=$(realpath "$1")
suite=$2
shards=${3:-4}
rounds=${4:-5}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export HOME=$work # GNU parallel's citation notice, once
balance() { python3 -c 'import json, sys; print("%.3f" % json.load(open(sys.argv[1]))["merged"]["longest_over_mean"])' "$1/report.json"; }
median() { sort -g | awk '{v[NR] = $1} END {print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2}'; }
"$shadelab" suite run "$suite" --out "$work/whole" >/dev/null
: >"$work/hash.balance"; : >"$work/durations.balance"
for round in $(seq "$rounds"); do
    for split in hash durations; do
        extra=()
        [ "$split" = durations ] && extra=(--durations "$work/whole/results.csv")
        rm -rf "$work/$split"
        seq "$shards" | parallel --will-cite -j 2 "$shadelab" suite run "$suite" --shard "{}/$shards" "${extra[@]}" \
            --out "$work/$split/{}" -j 1 >/dev/null
        "$shadelab" suite merge $(seq -f "$work/$split/%g" "$shards") --out "$work/$split/merged" >/dev/null
        balance "$work/$split/merged" >>"$work/$split.balance"
    done
    echo "round $round: by hash $(tail -1 "$work/hash.balance"), by durations $(tail -1 "$work/durations.balance")" >&2
done
echo "$shards shards of $suite, $rounds rounds, longest shard's summed case durations over the mean (medians):"
echo "  split by hash       $(median <"$work/hash.balance")"
echo "  split by durations  $(median <"$work/durations.balance")"
