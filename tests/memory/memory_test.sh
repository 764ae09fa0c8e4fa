#!/usr/bin/env bash
# Peak memory of shadelab against the bound docs/hostile.md states, on the hostile inputs of
# tests/support/hostile_gltf.h and on ordinary models, measured with getrusage
# (shadelab_peak_rss). Each case also checks its outcome: rendered, or refused in one line.
# Usage: memory_test.sh SHADELAB PEAK_RSS HOSTILE_FILES SOURCE_DIR [--report]
# --report prints each case's peak and time as a Markdown table (docs/hostile.md quotes it).
set -u
shadelab=$1 peak_rss=$2 hostile_files=$3 source_dir=$4 report=${5:-}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# shellcheck source-path=SCRIPTDIR source=../support/harness.sh
source "$(dirname "${BASH_SOURCE[0]}")/../support/harness.sh"

"$hostile_files" "$work/h" || { echo "FAIL: $hostile_files did not write the cases"; exit 1; }

# The bound, in KiB: 256 MiB + 6 x I + 64 x O + 20 x V + 8 x P, where I is the bytes read (the
# model and the files it names), O the output pixels, V the accessor values and P the image
# pixels decoded, which the budgets hold to V <= 2^22 + 2 I and P <= 2^24 + 16 I.
# bound_kib I O [V P]: V and P default to their budgets (the worst a file of I bytes may ask).
bound_kib() {
    local i=$1 o=$2 v=${3:-$(((1 << 22) + 2 * $1))} p=${4:-$(((1 << 24) + 16 * $1))}
    echo $(((256 * 1024 * 1024 + 6 * i + 64 * o + 20 * v + 8 * p) / 1024))
}

[ -n "$report" ] && printf '| case | outcome | input bytes | peak RSS | bound | wall |\n| --- | --- | ---: | ---: | ---: | ---: |\n'

# measure NAME EXPECT INPUT_BYTES OUTPUT_PIXELS V P -- ARGS: runs shadelab ARGS under the meter.
# EXPECT is "ok" (exit 0, no stderr but warnings) or the text of the one-line refusal (exit 2).
# V and P: "-" for their budgets.
measure() {
    local name=$1 expect=$2 input=$3 pixels=$4 v=$5 p=$6
    shift 7
    timeout -k 5 120 "$peak_rss" "$shadelab" "$@" >"$work/out" 2>"$work/err"
    local code=$?
    local meter kib ms
    meter=$(tail -1 "$work/err")
    kib=$(sed -n 's/^peak_rss_kib=\([0-9]*\) wall_ms=[0-9]*$/\1/p' <<<"$meter")
    ms=$(sed -n 's/^peak_rss_kib=[0-9]* wall_ms=\([0-9]*\)$/\1/p' <<<"$meter")
    local said
    said=$(head -n -1 "$work/err")
    if [ -z "$kib" ]; then
        fail "$name: no measurement (exit $code): $(cat "$work/err")"
        return
    fi
    local bound
    if [ "$v" = - ]; then bound=$(bound_kib "$input" "$pixels"); else bound=$(bound_kib "$input" "$pixels" "$v" "$p"); fi
    local outcome
    if [ "$expect" = ok ]; then
        outcome=rendered
        [ "$code" -eq 0 ] || { fail "$name: exit $code, expected 0: $said"; return; }
    else
        outcome=refused
        [ "$code" -eq 2 ] || { fail "$name: exit $code, expected 2: $said"; return; }
        [ "$(printf '%s\n' "$said" | grep -c .)" -eq 1 ] || { fail "$name: not one line: $said"; return; }
        grep -qF -- "$expect" <<<"$said" || { fail "$name: does not say '$expect': $said"; return; }
    fi
    if [ "$kib" -le "$bound" ]; then pass; else fail "$name: peak $kib KiB over the bound of $bound KiB"; fi
    [ -n "$report" ] && printf '| %s | %s | %s | %d MiB | %d MiB | %.2f s |\n' "$name" "$outcome" "$input" \
        $((kib / 1024)) $((bound / 1024)) "$(awk -v m="$ms" 'BEGIN {print m / 1000}')"
    return 0
}

size_of() { stat -c %s "$1"; }
small=$((64 * 48))
h=$work/h
for case in accessor-past-view:"do not fit buffer view 0 (48 bytes)" \
            stride-past-view:"with stride 252 from byte 0 do not fit buffer view 0" \
            zero-accessors:"past shadelab's budget for this file of" \
            image-header-huge:"16384x16384 pixels, past shadelab's budget for the images" \
            used-large-image:"8192x8192 pixels, past shadelab's budget for the images" \
            unused-huge-images:ok nesting-4000:"nests deeper than shadelab's limit" nesting-64:ok \
            image-data-uri:ok; do
    name=${case%%:*} expect=${case#*:}
    measure "$name.gltf" "$expect" "$(size_of "$h/$name.gltf")" $small - - -- render "$h/$name.gltf" -o "$work/o.png" --size 64x48
done
for case in glb-bin-past-end:"8 more than the file holds" image-view-far-offset:"run past the end of buffer 0" \
            image-view-past-buffer:"run past the end of buffer 0" image-view-valid:ok; do
    name=${case%%:*} expect=${case#*:}
    measure "$name.glb" "$expect" "$(size_of "$h/$name.glb")" $small - - -- render "$h/$name.glb" -o "$work/o.png" --size 64x48
done
# A large file of data URIs, nothing in it decoded but one triangle: the cost of reading it.
measure big-data-uri.gltf ok "$(size_of "$h/big-data-uri.gltf")" $small 9 0 -- render "$h/big-data-uri.gltf" -o "$work/o.png" --size 64x48
# diff of two PNGs that decode to 1 GiB each: refused from the header.
measure "diff huge.png huge.png" "larger than shadelab's limit of 67108864 pixels" $((2 * $(size_of "$h/huge.png"))) 0 0 0 \
    -- diff "$h/huge.png" "$h/huge.png"

# Ordinary work: the default scene, the assets, a Khronos sample, the cpu backend, compare.
measure "default 800x600" ok 0 $((800 * 600)) - - -- render -o "$work/o.png"
measure "default 1920x1080" ok 0 $((1920 * 1080)) - - -- render -o "$work/o.png" --size 1920x1080
measure "default 800x600, cpu" ok 0 $((800 * 600)) - - -- render -o "$work/o.png" --backend cpu
measure "compare default 800x600" ok 0 $((2 * 800 * 600)) - - -- compare
# --mode auto draws 4 to 11 images to decide, and subdivides (docs/auto.md, "Memory").
measure "auto default 800x600" ok 0 $((800 * 600)) - - -- render -o "$work/o.png" --mode auto
measure "auto default 1920x1080, E = 1" ok 0 $((1920 * 1080)) - - -- render -o "$work/o.png" --mode auto \
    --size 1920x1080 --max-error 1
for asset in teapot plane; do
    input=$(($(size_of "$source_dir/assets/$asset.gltf") + $(size_of "$source_dir/assets/$asset.bin")))
    [ "$asset" = plane ] && input=$((input + $(size_of "$source_dir/assets/plane-checker.png")))
    measure "$asset.gltf" ok "$input" $((800 * 600)) - - -- render "$source_dir/assets/$asset.gltf" -o "$work/o.png"
done
box=/usr/share/assimp/models/glTF2/BoxTextured-glTF
measure "BoxTextured (Khronos)" ok "$(du -cb "$box"/* | tail -1 | cut -f1)" $((800 * 600)) - - -- render "$box/BoxTextured.gltf" -o "$work/o.png"

verdict memory
