#!/usr/bin/env bash
# How smooth a camera drag is in `view --mode auto` beside `view --mode phong`: the same scripted
# drag (a screenshot, then the Left arrow, 5 degrees a frame: --keys 'S,Left*N' --frames N+1,
# uncapped) in each mode,
# in rounds that alternate the modes, in one Xvfb server. Per mode: the median frame time over
# every frame of every round but each run's first (which uploads the scene), the median of the
# rounds' worst frames, and the worst of all; for auto, how many predictions the chooser made.
#
#   app/measure/measure_auto_drag.sh BUILD_DIR [ROUNDS] [FRAMES] [SCENE SIZE]...
#
# Default: 5 rounds of 120 frames on the bench's largest mesh (torus:1024 at 800x600) and the
# meshes whose prediction takes longest (teapot:16 and torus:512 at 1920x1080). A measurement,
# not a test: the machine's load moves every figure, so compare numbers from one run only.
set -euo pipefail
build=${1:?usage: measure_auto_drag.sh BUILD_DIR [ROUNDS] [FRAMES] [SCENE SIZE]...}
rounds=${2:-5}
frames=${3:-120}
shift $(($# < 3 ? $# : 3))
cases=("$@")
[ ${#cases[@]} -gt 0 ] || cases=(torus:1024 800x600 teapot:16 1920x1080 torus:512 1920x1080)
shadelab=$build/shadelab
command -v Xvfb >/dev/null || { echo "measure_auto_drag: Xvfb is not installed (apt-get install xvfb)" >&2; exit 1; }
[ -x "$shadelab" ] || { echo "measure_auto_drag: $shadelab is not built" >&2; exit 1; }

work=$(mktemp -d)
Xvfb -displayfd 3 -screen 0 1920x1200x24 -nolisten tcp 3>"$work/display" 2>/dev/null &
xvfb=$!
trap 'kill $xvfb 2>/dev/null; rm -rf "$work"' EXIT
for _ in $(seq 50); do [ -s "$work/display" ] && break; sleep 0.1; done
export DISPLAY=":$(cat "$work/display")"

median() { sort -g | awk '{v[NR] = $1} END {print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2}'; }
max() { sort -g | tail -1; }

echo "| scene | size | mode | median frame ms | median of the rounds' worst ms | worst ms | predictions a drag (median) |"
echo "| --- | --- | --- | ---: | ---: | ---: | ---: |"
for ((c = 0; c < ${#cases[@]}; c += 2)); do
    scene=${cases[c]} size=${cases[c + 1]}
    rm -f "$work"/frames-* "$work"/worst-* "$work"/predictions
    for round in $(seq "$rounds"); do
        for mode in phong auto; do
            # --frame-times: each frame's time, one a line.
            # S first: auto's first choice made before the drag (as a person presses A and
            # looks before dragging); the first frame, S's, is left out like the upload's.
            "$shadelab" view --frame-times "$work/run" --procedural "$scene" --mode "$mode" --size "$size" \
                --frames $((frames + 1)) --keys "S,Left*$frames" --screenshot "$work/shot.png" >"$work/out" 2>&1
            tail -n +2 "$work/run" >>"$work/frames-$mode"
            tail -n +2 "$work/run" | max >>"$work/worst-$mode"
            [ "$mode" = auto ] && sed -n 's/^auto [0-9]*: \([0-9]*\) predictions.*/\1/p' "$work/out" >>"$work/predictions"
        done
    done
    for mode in phong auto; do
        predictions=-
        [ "$mode" = auto ] && predictions=$(median <"$work/predictions")
        echo "| $scene | $size | $mode | $(median <"$work/frames-$mode") | $(median <"$work/worst-$mode") | $(max <"$work/worst-$mode") | $predictions |"
    done
done
