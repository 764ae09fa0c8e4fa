#!/usr/bin/env bash
# The images a refactor must leave byte for byte as they were: every asset and procedural scene
# in flat, Gouraud, Phong and auto on every backend, a few settings that pick other shader
# variants, the exact backend, compare's heat map, and bench's charts and report redrawn from
# docs/trade/bench.json (no measuring). Prints one "sha256  name" line per file, sorted.
#   tests/support/image_digests.sh build/shadelab OUTDIR > digests.txt
# Run it before and after a change and diff the two lists (docs/testing.md, "Refactors").
set -euo pipefail
shadelab=$1
out=$2
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
mkdir -p "$out"
size=160x120
backends=(egl cpu)
"$shadelab" info 2>/dev/null | grep -q osmesa && backends+=(osmesa)

scenes=()
for model in "$root"/assets/*.gltf; do scenes+=("file:$model"); done
for p in sphere:12 sphere:48 torus:16 teapot:4 plane:4; do scenes+=("proc:$p"); done

render() { # name, args...
    local name=$1; shift
    "$shadelab" render "$@" --size $size -o "$out/$name.png" >/dev/null 2>"$out/$name.err" \
        || echo "FAILED $name: $(head -c 300 "$out/$name.err")" >&2
}
for scene in "${scenes[@]}"; do
    kind=${scene%%:*}; what=${scene#*:}
    if [ "$kind" = file ]; then args=("$what"); tag=$(basename "$what" .gltf)
    else args=(--procedural "$what"); tag=${what//:/-}; fi
    for backend in "${backends[@]}"; do
        for mode in flat gouraud phong auto; do
            render "$tag.$backend.$mode" "${args[@]}" --backend "$backend" --mode "$mode"
        done
        render "$tag.$backend.mediump" "${args[@]}" --backend "$backend" --precision mediump
        render "$tag.$backend.screen" "${args[@]}" --backend "$backend" --interpolation screen --mode gouraud
        render "$tag.$backend.averaged" "${args[@]}" --backend "$backend" --normals averaged --specular-guard
    done
    if [ "$kind" = proc ]; then
        render "$tag.exact.phong" "${args[@]}" --backend exact --samples 1
    fi
done
render sphere.cpu.half --backend cpu --reference-precision half
"$shadelab" compare --procedural teapot:4 --mode gouraud --size $size --heatmap "$out/teapot-heatmap.png" \
    >/dev/null 2>&1 || true
"$shadelab" render --procedural torus:16 --size $size --mode auto --json -o "$out/torus-auto-json.png" > "$out/torus-auto.json" 2>/dev/null || echo "FAILED auto --json" >&2
"$shadelab" render --procedural teapot:4 --size $size --mode auto --explain -o "$out/teapot-auto-explain.png" > "$out/teapot-auto.txt" 2>/dev/null || echo "FAILED auto --explain" >&2
# The decision without its timings and the folder's name: the rest is deterministic.
sed -i -E -e "s|$out|OUT|g" -e 's/"decide_ms": [0-9.e+-]+/"decide_ms": T/' -e 's/predicted in [0-9.]+ ms/predicted in T/' "$out/torus-auto.json" "$out/teapot-auto.txt"
mkdir -p "$out/bench"
cp "$root/docs/trade/bench.json" "$out/bench/"
"$shadelab" bench --from "$out/bench/bench.json" --markdown "$out/bench/report.md" >/dev/null 2>&1 \
    || echo "FAILED bench --from" >&2
cd "$out"
find . -type f \( -name '*.png' -o -name '*.svg' -o -name '*.md' -o -name '*.csv' -o -name '*.json' -o -name '*.txt' \) \
    -print0 | sort -z | xargs -0 sha256sum
