#!/usr/bin/env bash
# Reading a glTF costs time linear in its size: the same file at 10^4, 10^5 and 10^6 elements
# of one array (nodes that each draw the quad, empty samplers, accessors, empty materials) is
# rendered, and the time per element must not grow with the count; the peak memory is held to
# docs/hostile.md's bound. A ratio measured in one run, never an absolute time. (Before the
# loader counted the JSON's depth in one pass, nlohmann's parse callback made a million
# samplers take minutes: the time per element grew about tenfold from 10^5 to 10^6.)
# Usage: scaling_test.sh SHADELAB PEAK_RSS [--report]
set -u
shadelab=$1
peak_rss=$2
report=${3:-}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# pass, fail and the counters: the harness the suite's and the bench's shell tests share
# shellcheck source-path=SCRIPTDIR source=../suite/lib.sh
source "$(dirname "${BASH_SOURCE[0]}")/../suite/lib.sh"

# make_gltf KIND N: $work/KIND-N.gltf, a quad (its buffer a data URI) plus N elements of KIND.
make_gltf() {
    python3 - "$1" "$2" "$work/$1-$2.gltf" <<'EOF'
import base64, json, struct, sys
kind, n, path = sys.argv[1], int(sys.argv[2]), sys.argv[3]
data = struct.pack("<12f", 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0) + struct.pack("<6H", 0, 1, 2, 0, 2, 3)
d = {"asset": {"version": "2.0"},
     "buffers": [{"byteLength": len(data), "uri": "data:application/octet-stream;base64," + base64.b64encode(data).decode()}],
     "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 48}, {"buffer": 0, "byteOffset": 48, "byteLength": 12}],
     "accessors": [{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]},
                   {"bufferView": 1, "componentType": 5123, "count": 6, "type": "SCALAR"}],
     "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
     "nodes": [{"mesh": 0}], "scenes": [{"nodes": [0]}], "scene": 0}
if kind == "nodes":  # a million instances of the quad, on a grid
    d["nodes"] = [{"mesh": 0, "translation": [i % 1000, i // 1000, 0]} for i in range(max(n, 1))]
    d["scenes"] = [{"nodes": list(range(max(n, 1)))}]
elif kind == "samplers":
    d["samplers"] = [{} for _ in range(n)]
elif kind == "accessors":
    d["accessors"] += [{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3"} for _ in range(n)]
elif kind == "materials":
    d["materials"] = [{} for _ in range(n)]
json.dump(d, open(path, "w"), separators=(",", ":"))
EOF
}

# run NAME FILE: renders FILE under the meter; sets seconds, kib and bytes.
run() {
    timeout -k 5 120 "$peak_rss" "$shadelab" render "$2" -o "$work/out.png" --size 64x48 >/dev/null 2>"$work/err"
    local code=$?
    local meter
    meter=$(tail -1 "$work/err")
    kib=$(sed -n 's/^peak_rss_kib=\([0-9]*\) .*/\1/p' <<<"$meter")
    seconds=$(sed -n 's/^peak_rss_kib=[0-9]* wall_ms=\([0-9]*\)$/\1/p' <<<"$meter" | awk '{print $1 / 1000}')
    bytes=$(stat -c %s "$2")
    if [ "$code" -ne 0 ] || [ -z "$kib" ]; then fail "$1: exit $code: $(head -3 "$work/err")"; return 1; fi
    return 0
}

[ -n "$report" ] && printf '| elements | 10^4 | 10^5 | 10^6 | per element, 10^5 | per element, 10^6 | peak at 10^6 |\n| --- | ---: | ---: | ---: | ---: | ---: | ---: |\n'
for kind in nodes samplers accessors materials; do
    make_gltf "$kind" 0
    run "$kind-0" "$work/$kind-0.gltf" || continue
    base=$seconds
    declare -A took=()
    ok=1
    for n in 10000 100000 1000000; do
        make_gltf "$kind" "$n"
        run "$kind-$n" "$work/$kind-$n.gltf" || { ok=0; break; }
        took[$n]=$seconds
        # docs/hostile.md's bound for a file of I bytes and E elements, with the value and
        # pixel budgets at their most: 464 MiB + 174 I + 2.5 KiB E.
        bound=$(((464 * 1048576 + 174 * bytes + 2560 * (n + 6)) / 1024))
        [ "$kib" -le "$bound" ] && pass || fail "$kind-$n: peak $((kib / 1024)) MiB over the bound of $((bound / 1024)) MiB"
        rm -f "$work/$kind-$n.gltf"
    done
    [ "$ok" = 1 ] || continue
    # The time each element adds (the empty file's taken off), at 10^5 and at 10^6; and the
    # whole time per element at 10^6 against 10^4's (start-up included, so it can only fall
    # unless the cost per element grows).
    verdict=$(awk -v b="$base" -v a="${took[10000]}" -v m="${took[100000]}" -v l="${took[1000000]}" 'BEGIN {
        p5 = (m - b) / 1e5; p6 = (l - b) / 1e6
        if (p5 < 1e-7) p5 = 1e-7
        printf "%.2f %.2f %.3g %.3g", p6 / p5, (l / 1e6) / (a / 1e4), p5 * 1e6, p6 * 1e6 }')
    read -r growth overall p5 p6 <<<"$verdict"
    awk -v g="$growth" 'BEGIN { exit !(g <= 3) }' && pass \
        || fail "$kind: the time per element grew ${growth}x from 10^5 to 10^6 ($p5 us, then $p6 us)"
    awk -v g="$overall" 'BEGIN { exit !(g <= 1) }' && pass \
        || fail "$kind: the time per element at 10^6 is ${overall}x that at 10^4, start-up included"
    [ -n "$report" ] && printf '| %s | %.2f s | %.2f s | %.2f s | %s us | %s us | %d MiB |\n' "$kind" "${took[10000]}" \
        "${took[100000]}" "${took[1000000]}" "$p5" "$p6" $((kib / 1024))
    unset took
done
verdict scaling
