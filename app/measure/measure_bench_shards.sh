#!/usr/bin/env bash
# The bench in shards (docs/usage.md, "The bench in shards"): N shards of a matrix run one after another on
# this machine, each with the machine to itself as on N machines of its own, cut by the
# fixed-seed shuffle; then N more cut by the first shards' group times (--durations); each set
# merged. Prints every shard's wall time and groups, and the longest shard over the mean.
# Usage: measure_bench_shards.sh SHADELAB_BINARY OUT_DIR [SHARDS=4] [MATRIX OPTIONS...]
# (no matrix options: the full matrix, about half an hour a set here)
set -eu
shadelab=$(realpath "$1")
out=$2
shards=${3:-4}
shift 3 || shift $#
matrix=("$@")
mkdir -p "$out"
summary() { # SET_DIR: each shard's seconds and groups, then the balance
    python3 - "$1/merged/bench.json" <<'PY'
import json, sys
merged = json.load(open(sys.argv[1]))
totals = []
for record in merged["shards"]:
    totals.append(record["total_seconds"])
    groups = [g["group"] for g in record["groups"]]
    print("  shard %s: %7.1f s, %2d groups (%s)" % (record["shard"], record["total_seconds"], len(groups), ", ".join(groups)))
mean = sum(totals) / len(totals)
print("  longest %.1f s, mean %.1f s: longest over mean %.3f; %d cells, %.1f s in all" %
      (max(totals), mean, max(totals) / mean, len(merged["rows"]), sum(totals)))
PY
}
for split in hash durations; do
    extra=()
    [ "$split" = durations ] && extra=(--durations "$out/hash/merged/bench.json")
    for k in $(seq "$shards"); do
        # Each shard computes its own exact images (as on a machine of its own), none shared.
        "$shadelab" bench "${matrix[@]}" --shard "$k/$shards" "${extra[@]}" --no-progress --out "$out/$split/$k" >/dev/null 2>&1
    done
    "$shadelab" bench --merge $(seq -f "$out/$split/%g" "$shards") --out "$out/$split/merged" >/dev/null 2>&1
    echo "$shards shards by $split:"
    summary "$out/$split"
done
