#!/usr/bin/env bash
# --mode auto's prediction held to what it draws over a sweep of procedural cells: each run of
# `render --verify` draws the predicted choice and a fresh Phong image on egl and reports a
# primitive over budget or measured above its bound (docs/auto.md "Fewer triangles"). Prints a
# line per run and, last, how many runs broke either.
#
#   app/measure/measure_auto_verify.sh BUILD_DIR [procedural|files|all]
#
# The procedural sweep: sphere and torus at 64, 256 and 1024, the teapot at 16, 32 and 64;
# 640x480 and 1920x1080; E = 1, 2, 4, 8; the default view and two others. 216 runs, about 10
# minutes here. The files sweep: the same meshes at 256 and 1024 (the teapot at 32 and 64)
# written as glTF files by shadelab-make-assets --procedural (no layout: simplified patch by
# patch, choice/patch_bound.h); E = 2 and 8; 72 runs, about 15 minutes. Default: all.
set -euo pipefail
build=${1:?usage: measure_auto_verify.sh BUILD_DIR [procedural|files|all]}
which=${2:-all}
shadelab="$build/shadelab"
image=$(mktemp --suffix=.png)
files=$(mktemp -d)
trap 'rm -rf "$image" "$files"' EXIT
runs=0
broken=0
# One render --verify of MODEL (--procedural SPEC, or a file) at SIZE, E, VIEW.
verify() {
    local name=$1 size=$2 budget=$3 view=$4
    shift 4
    local direction=()
    [ "$view" = default ] || direction=(--view-direction "$view")
    local rc=0 out bad chosen
    out=$("$shadelab" render "$@" --size "$size" --mode auto --max-error "$budget" \
        "${direction[@]}" --verify -o "$image" 2>&1) || rc=$?
    bad=$(grep -c 'over the budget\|above its predicted bound' <<<"$out" || true)
    chosen=$( (grep -o 'verify: predicted [^;]* at [0-9.]* ms' <<<"$out" || true) | head -1 | sed 's/^verify: predicted //; s/ at [0-9.]* ms$//')
    echo "$name $size E$budget view $view: exit $rc, $bad broken, $chosen"
    runs=$((runs + 1))
    if [ "$rc" != 0 ] || [ "$bad" != 0 ]; then broken=$((broken + 1)); fi
}
views=(default -1,0.2,0.3 0.1,1,0.1)
if [ "$which" != files ]; then
for spec in sphere:64 sphere:256 sphere:1024 torus:64 torus:256 torus:1024 teapot:16 teapot:32 teapot:64; do
    for size in 640x480 1920x1080; do
        for budget in 1 2 4 8; do
            for view in "${views[@]}"; do
                verify "$spec" "$size" "$budget" "$view" --procedural "$spec"
            done
        done
    done
done
fi
if [ "$which" != procedural ]; then
    specs=(sphere:256 sphere:1024 torus:256 torus:1024 teapot:32 teapot:64)
    args=()
    for spec in "${specs[@]}"; do args+=(--procedural "$spec"); done
    "$build/shadelab-make-assets" "${args[@]}" "$files"
    for spec in "${specs[@]}"; do
        for size in 640x480 1920x1080; do
            for budget in 2 8; do
                for view in "${views[@]}"; do
                    verify "file $spec" "$size" "$budget" "$view" "$files/${spec/:/-}.gltf"
                done
            done
        done
    done
fi
echo "$runs runs, $broken over budget or above their bound"
