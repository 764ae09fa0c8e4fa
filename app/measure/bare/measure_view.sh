#!/usr/bin/env bash
# The viewer beside glmark2's shading scene, in the same X server, one after the other.
#
#   app/measure/bare/measure_view.sh BUILD_DIR [ROUNDS]
#
# glmark2 (Debian 12 package glmark2-es2-x11: `apt-get install glmark2-es2-x11`) draws its
# 14,348-triangle cat with Gouraud and Phong shading at 800x600 through EGL on X11; shadelab
# draws the Bezier teapot at 15 segments (14,280 triangles) in the same size and modes, through
# GLX (its default) and through EGL (SHADELAB_VIEW_CONTEXT=egl, glmark2's way). Both run
# uncapped (glmark2 --swap-mode immediate, shadelab --frames). ROUNDS (default 3) alternates the
# programs; the table gives each one's median over the rounds. A measurement, not a test: the
# machine's load moves every figure, so compare numbers from one run only.
set -euo pipefail
build=${1:?usage: measure_view.sh BUILD_DIR [ROUNDS]}
rounds=${2:-3}
shadelab=$build/shadelab
command -v glmark2-es2 >/dev/null || { echo "measure_view: glmark2-es2 is not installed (apt-get install glmark2-es2-x11)" >&2; exit 1; }
command -v Xvfb >/dev/null || { echo "measure_view: Xvfb is not installed (apt-get install xvfb)" >&2; exit 1; }
[ -x "$shadelab" ] || { echo "measure_view: $shadelab is not built" >&2; exit 1; }

work=$(mktemp -d)
Xvfb -displayfd 3 -screen 0 1280x1024x24 -nolisten tcp 3>"$work/display" 2>/dev/null &
xvfb=$!
trap 'kill $xvfb 2>/dev/null; rm -rf "$work"' EXIT
for _ in $(seq 50); do [ -s "$work/display" ] && break; sleep 0.1; done
export DISPLAY=":$(cat "$work/display")"

median() { sort -g | awk '{v[NR] = $1} END {print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2}'; }

for round in $(seq "$rounds"); do
    for mode in gouraud phong; do
        # glmark2 prints "[shading] shading=phong: FPS: 48 FrameTime: 20.833 ms".
        glmark2-es2 --size 800x600 --swap-mode immediate -b "shading:shading=$mode:duration=5" 2>&1 \
            | sed -n 's/.*FrameTime: \([0-9.]*\) ms.*/\1/p' >>"$work/glmark2-$mode"
        for api in glx egl; do
            # shadelab prints "300 frames at 800x600 (...): frame time mean M ms, median D ms ...".
            SHADELAB_VIEW_CONTEXT=$api "$shadelab" view --procedural teapot:15 --mode "$mode" \
                --size 800x600 --frames 300 2>&1 | sed -n 's/.*median \([0-9.]*\) ms.*/\1/p' >>"$work/shadelab-$api-$mode"
        done
    done
done

echo "| program (800x600) | Gouraud frame time | Phong frame time |"
echo "| --- | ---: | ---: |"
row() {
    local label=$1 name=$2 g p
    g=$(median <"$work/$name-gouraud"); p=$(median <"$work/$name-phong")
    awk -v l="$label" -v g="$g" -v p="$p" 'BEGIN {printf "| %s | %.2f ms (%.0f fps) | %.2f ms (%.0f fps) |\n", l, g, 1000 / g, p, 1000 / p}'
}
row "glmark2-es2 shading, the cat (14,348 triangles), EGL on X11" glmark2
row "shadelab view, teapot:15 (14,280 triangles), GLX" shadelab-glx
row "shadelab view, teapot:15 (14,280 triangles), EGL on X11" shadelab-egl
echo
echo "medians of $rounds rounds; $(date -u +%Y-%m-%d), $(uname -m), load $(cut -d' ' -f1-3 /proc/loadavg)"
