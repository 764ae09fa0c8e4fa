#!/usr/bin/env bash
# `shadelab view` under a real X server (label window): starts its own Xvfb, drives the window
# with real X key and mouse events (xdotool, through XTEST), grabs the framebuffer with the S
# key, and checks the pixels against `shadelab render` for the same mode and camera.
# Usage: window_test.sh SHADELAB_BINARY SOURCE_DIR
set -u
shadelab=$1
source_dir=$2
asset=$source_dir/assets/sphere.gltf
work=$(mktemp -d)
xvfb_pid=
viewer_pid=
cleanup() {
    [ -n "$viewer_pid" ] && kill "$viewer_pid" 2>/dev/null
    [ -n "$xvfb_pid" ] && kill "$xvfb_pid" 2>/dev/null
    rm -rf "$work"
}
trap cleanup EXIT
# No calibration of the machine's user decides what --mode auto draws here (choice/cost_file.h).
export XDG_CONFIG_HOME="$work/config"
unset SHADELAB_COST_MODEL
# shellcheck source-path=SCRIPTDIR source=../support/harness.sh
source "$(dirname "${BASH_SOURCE[0]}")/../support/harness.sh"
fatal() { echo "FAIL: $*"; [ -f "$work/view.log" ] && cat "$work/view.log"; exit 1; }

# The window's default framebuffer is the X visual's format (BGRA), render's is an RGBA8 FBO;
# llvmpipe rounds a handful of fragments one step differently between the two (measured on the
# 400x300 sphere: flat 0 pixels, Gouraud 13 and Phong 3 of 480000 at 800x600, never more than
# 1/255). So: at most 0.05% of pixels one step off, none more.
window_tolerance=(--fail 0.5/255 --failpercent 0.05 --hardfail 1.5/255)
# Modes "must differ": more than 1% of the pixels more than 2 steps apart (measured on this
# sphere: flat/Gouraud about 60%, Gouraud/Phong about 15%).
differ_tolerance=(--fail 2/255 --failpercent 1)

# same A B: within the window tolerance (exit 0); differs A B: clearly different (exit 1).
same() {
    "$shadelab" diff "$2" "$3" "${window_tolerance[@]}" >"$work/diff.out" 2>&1
    local code=$?
    [ "$code" -eq 0 ] && pass || fail "$1: $(basename "$2") and $(basename "$3") should match (diff exit $code): $(tail -3 "$work/diff.out" | tr '\n' ' ')"
}
identical() {
    # Equal pixels make equal files (the same encoder, no time stamps): cmp first, which is
    # much quicker; the exact diff decides when the files differ.
    cmp -s "$2" "$3" && { pass; return; }
    "$shadelab" diff "$2" "$3" >"$work/diff.out" 2>&1
    local code=$?
    [ "$code" -eq 0 ] && pass || fail "$1: $(basename "$2") and $(basename "$3") should be identical (diff exit $code)"
}
differs() {
    "$shadelab" diff "$2" "$3" "${differ_tolerance[@]}" >"$work/diff.out" 2>&1
    local code=$?
    [ "$code" -eq 1 ] && pass || fail "$1: $(basename "$2") and $(basename "$3") should differ (diff exit $code): $(tail -3 "$work/diff.out" | tr '\n' ' ')"
}

# --- before any window: errors need no display ------------------------------------------
DISPLAY= "$shadelab" view "$asset" >"$work/out" 2>"$work/err"
code=$?
[ "$code" -eq 2 ] && grep -q "no display" "$work/err" && grep -q "shadelab render" "$work/err" &&
    [ "$(wc -l <"$work/err")" -eq 1 ] && pass || fail "view without a display: exit $code: $(cat "$work/err")"
# A model that fails to load: the same message as render, before (and without) a display.
DISPLAY= "$shadelab" view "$work/missing.gltf" 2>"$work/view-err"
code=$?
"$shadelab" render "$work/missing.gltf" -o "$work/x.png" 2>"$work/render-err"
[ "$code" -eq 2 ] && [ -s "$work/view-err" ] && cmp -s "$work/view-err" "$work/render-err" && pass ||
    fail "view of a missing model: exit $code, '$(cat "$work/view-err")' vs render's '$(cat "$work/render-err")'"
# view's --backend names the window's EGL driver (issue 41); osmesa draws no window.
"$shadelab" view --backend osmesa >/dev/null 2>"$work/err"
[ $? -eq 2 ] && grep -q -- "view: --backend: 'osmesa' is not one of egl, egl:llvmpipe, egl:softpipe or egl:zink" "$work/err" \
    && pass || fail "view --backend osmesa: $(cat "$work/err")"
"$shadelab" view --help >"$work/help" 2>&1 && grep -q "Esc / Q" "$work/help" && grep -q "3 / P" "$work/help" &&
    pass || fail "view --help lists the keys"

# --- the X server ------------------------------------------------------------------------
Xvfb -displayfd 3 -screen 0 1024x768x24 -nolisten tcp 3>"$work/display" >"$work/xvfb.log" 2>&1 &
xvfb_pid=$!
for _ in $(seq 100); do [ -s "$work/display" ] && break; sleep 0.1; done
[ -s "$work/display" ] || fatal "Xvfb did not start: $(cat "$work/xvfb.log")"
export DISPLAY=:$(head -1 "$work/display")

# --- the references: render with the same options ----------------------------------------
size=400x300
"$shadelab" render "$asset" --size $size --mode all -o "$work/render.png" >/dev/null || fatal "render"
"$shadelab" render "$asset" --size $size --shininess 64 -o "$work/render-shiny.png" >/dev/null &&
"$shadelab" render "$asset" --size $size --normals face -o "$work/render-face.png" >/dev/null &&
"$shadelab" render "$asset" --size $size --interpolation screen -o "$work/render-screen.png" >/dev/null &&
"$shadelab" render "$asset" --size 520x360 -o "$work/render-resized.png" >/dev/null || fatal "render"
for e in 1 2 3; do
    "$shadelab" render "$asset" --size $size --mode auto --max-error $e -o "$work/render-auto$e.png" >/dev/null || fatal "render --mode auto"
done

# --- the window, driven by real key events -------------------------------------------------
"$shadelab" view "$asset" --size $size --screenshot "$work/shot-{n}.png" >"$work/view.log" 2>&1 &
viewer_pid=$!
window=$(timeout 15 xdotool search --sync --onlyvisible --name '^shadelab view' | head -1)
[ -n "$window" ] || fatal "no shadelab window appeared"
# No window manager: focus the window ourselves, and wait until the server has done so, so
# the first key press reaches it.
for _ in $(seq 50); do
    xdotool windowfocus "$window" 2>/dev/null
    [ "$(xdotool getwindowfocus 2>/dev/null)" = "$window" ] && break
    sleep 0.1
done
[ "$(xdotool getwindowfocus)" = "$window" ] || fatal "the viewer's window did not get the focus"

shots=0
# shot NAME XDOTOOL_ARGS...: runs the xdotool commands, presses S, waits for the screenshot
# line and keeps the PNG as NAME.png.
shot() {
    local name=$1
    shift
    [ $# -gt 0 ] && xdotool "$@"
    xdotool key s
    shots=$((shots + 1))
    for _ in $(seq 100); do
        [ "$(grep -c '^screenshot: ' "$work/view.log")" -ge $shots ] && break
        sleep 0.1
    done
    [ -f "$work/shot-$shots.png" ] || fatal "no screenshot after $name"
    mv "$work/shot-$shots.png" "$work/$name.png"
}

shot start
shot flat key 1
shot gouraud key 2
shot phong key 3
shot unmapped key x # a key the viewer does not map: nothing may change
shot f key f
shot g key g
shot p key p

identical "the untouched window is render's default (phong)" "$work/start.png" "$work/phong.png"
for mode in flat gouraud phong; do
    same "key for $mode against render --mode $mode" "$work/$mode.png" "$work/render-$mode.png"
done
differs "flat and Gouraud" "$work/flat.png" "$work/gouraud.png"
differs "Gouraud and Phong" "$work/gouraud.png" "$work/phong.png"
identical "F is 1" "$work/f.png" "$work/flat.png"
identical "G is 2" "$work/g.png" "$work/gouraud.png"
identical "P is 3" "$work/p.png" "$work/phong.png"
# Negative controls: an unmapped key changes nothing, and the window tolerance is tight enough
# to tell a mode key that failed to switch (the image stays the previous mode's).
identical "unmapped key" "$work/unmapped.png" "$work/phong.png"
"$shadelab" diff "$work/flat.png" "$work/render-gouraud.png" "${window_tolerance[@]}" >/dev/null
[ $? -eq 1 ] && pass || fail "negative control: flat must not pass as Gouraud"

# --- auto (A): the choice the prediction makes for this camera ------------------------------
# within E: every pixel within E steps of Phong, at most 0.01% covered in only one image.
within() {
    "$shadelab" diff "$3" "$4" --fail "$2.5/255" --failpercent 0.01 >"$work/diff.out" 2>&1
    local code=$?
    [ "$code" -eq 0 ] && pass || fail "$1: $(basename "$3") is not within $2 steps of $(basename "$4") (diff exit $code): $(tail -3 "$work/diff.out" | tr '\n' ' ')"
}
over() {
    "$shadelab" diff "$3" "$4" --fail "$2.5/255" --failpercent 0.01 >/dev/null 2>&1
    [ $? -eq 1 ] && pass || fail "negative control: $1: $(basename "$3") should be more than $2 steps from $(basename "$4")"
}
# the mix of the window's title: "auto 2: 1 gouraud x17 + phong" -> "1 gouraud x17 + phong"
mix_of() { sed -nE 's/^shadelab view \| auto [0-9]+: ([^|(]*[^ |(]).*/\1/p' <<<"$1"; }
# the choice a title shows: its mix and the triangles drawn ("1 gouraud x4 + phong, 2686 drawn"):
# two budgets may share a mix's name and cut differently
choice_of() {
    local mix drawn
    mix=$(mix_of "$1")
    drawn=$(sed -nE 's/.* triangles \(([0-9]+) drawn\).*/\1/p' <<<"$1")
    [ -n "$mix" ] && echo "$mix, $drawn drawn"
}
title_matches() {
    local title
    title=$(xdotool getwindowname "$window")
    echo "$title" | grep -Eq "$2" && pass || fail "$1: window title '$title' does not match '$2'"
}
auto_title='^shadelab view \| auto 2: 1 gouraud x[0-9]+ \+ phong \| shininess 32 \| 224 triangles \([0-9]+ drawn\)'
# A waits up to 250 ms for the choice (the sphere's takes 20 to 60 ms here), and draws Phong
# meanwhile if it is not ready: a busy machine may show "choosing" first, so the title is
# polled (no timing is asserted). S shows the choice for its own camera.
xdotool key a
for _ in $(seq 200); do xdotool getwindowname "$window" | grep -Eq '^shadelab view \| auto 2: [0-9]' && break; sleep 0.1; done
title_matches "A switches to auto and the title shows the mix" "$auto_title"
shot auto
mix2=$(choice_of "$(xdotool getwindowname "$window")")
same "the first auto frame against render --mode auto" "$work/auto.png" "$work/render-auto2.png"
within "auto within its budget of Phong" 2 "$work/auto.png" "$work/phong.png"
"$shadelab" diff "$work/auto.png" "$work/render-phong.png" "${window_tolerance[@]}" >/dev/null
[ $? -eq 1 ] && pass || fail "negative control: the auto frame must not pass as Phong"
shot auto3 key equal
title_matches "+ raises the budget" '^shadelab view \| auto 3: '
same "+ against render --mode auto --max-error 3" "$work/auto3.png" "$work/render-auto3.png"
shot auto1 key minus key minus
title_matches "- lowers it" '^shadelab view \| auto 1: '
same "- - against render --mode auto --max-error 1" "$work/auto1.png" "$work/render-auto1.png"
mix1=$(choice_of "$(xdotool getwindowname "$window")")
[ -n "$mix1" ] && [ "$mix1" != "$mix2" ] && pass || fail "the budget keys change the choice: E = 1 '$mix1', E = 2 '$mix2'"
xdotool key equal
# A scripted zoom, out (less subdivision needed) and then in past the start (more): each
# step's choice within budget of that step's Phong, and the choice (its mix, its triangles drawn) changes
# from step to step.
mixes="$mix2"
xdotool mousemove --window "$window" 200 150 # scroll events go to the window under the pointer
zoom_steps=("click 5 click 5" "click 5 click 5 click 5 click 5" "click --repeat 10 4")
for step in 1 2 3; do
    # shellcheck disable=SC2086 # the step is xdotool's words
    shot zoom-auto-$step ${zoom_steps[step - 1]}
    mixes="$mixes|$(choice_of "$(xdotool getwindowname "$window")")"
    shot zoom-phong-$step key 3
    within "zoom step $step: auto within 2 steps of Phong" 2 "$work/zoom-auto-$step.png" "$work/zoom-phong-$step.png"
    xdotool key a
done
shot zoom-gouraud key 2
over "Gouraud as it is at the last zoom step" 2 "$work/zoom-gouraud.png" "$work/zoom-phong-3.png"
changes=$(awk -F'|' '{ n = 0; for (i = 2; i <= NF; ++i) if ($i != $(i - 1) && $i != "") ++n; print n }' <<<"$mixes")
[ "$changes" -eq 3 ] && ! grep -q '||' <<<"|$mixes|" && pass || fail "each zoom step changes the choice: mixes '$mixes'"
# I is refused in auto (no candidate converges in screen space), and 3 leaves auto.
xdotool key a key i
for _ in $(seq 50); do grep -q "^I: auto chooses against perspective-correct Phong" "$work/view.log" && break; sleep 0.1; done
grep -q "^I: auto chooses against perspective-correct Phong" "$work/view.log" && pass || fail "I in auto is refused in one line"
shot back-to-phong key r key 3
identical "R and 3 after auto: Phong as before" "$work/back-to-phong.png" "$work/phong.png"

shot shiny key bracketright
shot unshiny key bracketleft
same "] doubles the shininess (render --shininess 64)" "$work/shiny.png" "$work/render-shiny.png"
identical "[ halves it back" "$work/unshiny.png" "$work/phong.png"

shot averaged key n
shot face key n
shot file key n
same "N N gives face normals (render --normals face)" "$work/face.png" "$work/render-face.png"
identical "a third N is back to the file's normals" "$work/file.png" "$work/phong.png"

shot screen key i
shot perspective key i
same "I gives screen-space interpolation" "$work/screen.png" "$work/render-screen.png"
identical "I again is perspective-correct" "$work/perspective.png" "$work/phong.png"

shot wire key w
shot nowire key w
differs "W draws the wireframe" "$work/wire.png" "$work/phong.png"
identical "W again removes it" "$work/nowire.png" "$work/phong.png"

# Orbiting is seen in flat mode: a smooth-shaded sphere looks the same from every side.
xdotool key 1
shot arrow key Left
differs "an arrow key orbits" "$work/arrow.png" "$work/flat.png"
xdotool key r
shot orbit mousemove --window "$window" 200 150 mousedown 1 mousemove --window "$window" 260 170 mouseup 1
shot zoom click 4
shot reset key r
differs "a mouse drag orbits" "$work/orbit.png" "$work/flat.png"
differs "scrolling zooms" "$work/zoom.png" "$work/orbit.png"
identical "R resets the camera" "$work/reset.png" "$work/flat.png"
xdotool key 3

shot light mousemove --window "$window" 200 150 keydown l mousemove --window "$window" 330 60 keyup l
shot unlit key r
differs "L + mouse moves the light" "$work/light.png" "$work/phong.png"
identical "R puts the light back" "$work/unlit.png" "$work/phong.png"

xdotool key h
for _ in $(seq 50); do grep -q "Esc / Q" "$work/view.log" && break; sleep 0.1; done
grep -q "Esc / Q" "$work/view.log" && pass || fail "H prints the keys"

# The sphere of assets/: 16 slices, 8 rings, 2 * 16 * (8 - 1) = 224 triangles.
title=$(xdotool getwindowname "$window")
echo "$title" | grep -Eq '^shadelab view \| phong \| shininess 32 \| 224 triangles \| [0-9.]+ fps [0-9.]+ ms' &&
    pass || fail "window title: '$title'"

# Resize: the framebuffer follows the window and the aspect ratio follows the framebuffer.
xdotool windowsize "$window" 520 360
sleep 0.5
shot resized
same "after a resize to 520x360, render --size 520x360" "$work/resized.png" "$work/render-resized.png"

xdotool key Escape
for _ in $(seq 50); do kill -0 "$viewer_pid" 2>/dev/null || break; sleep 0.1; done
if kill -0 "$viewer_pid" 2>/dev/null; then
    fail "Esc did not end the viewer"
else
    wait "$viewer_pid"
    code=$?
    [ "$code" -eq 0 ] && pass || fail "Esc: exit $code, expected 0: $(cat "$work/view.log")"
    viewer_pid=
fi

# --- scripted runs: --keys, --frames, T on a textured model --------------------------------
plane=$source_dir/assets/plane.gltf
"$shadelab" view "$plane" --size 200x150 --keys S,T,S,T,S,Esc --screenshot "$work/plane-{n}.png" \
    >"$work/plane.log" 2>&1 || fail "view plane --keys: $(cat "$work/plane.log")"
differs "T turns the texture off" "$work/plane-1.png" "$work/plane-2.png"
identical "T again turns it back on" "$work/plane-1.png" "$work/plane-3.png"
# A screenshot that cannot be written (a 4 KiB file-size limit): reported, the old file kept,
# the window goes on to the next key.
cp "$work/plane-1.png" "$work/plane-1.saved"
prlimit --fsize=4096 "$shadelab" view "$plane" --size 200x150 --keys S,Esc --screenshot "$work/plane-{n}.png" \
    >"$work/limited.log" 2>&1
grep -qF "$work/plane-1.png: cannot write: File too large" "$work/limited.log" && ! grep -q '^screenshot: ' "$work/limited.log" \
    && cmp -s "$work/plane-1.png" "$work/plane-1.saved" && ! compgen -G "$work/.plane-1.png.*.tmp" >/dev/null && pass \
    || fail "a screenshot under a file-size limit: $(cat "$work/limited.log")"
"$shadelab" view "$asset" --size 200x150 --frames 5 >"$work/frames.log" 2>&1
grep -Eq '^5 frames at 200x150 .*mean [0-9.]+ ms, median [0-9.]+ ms, worst [0-9.]+ ms' "$work/frames.log" && pass ||
    fail "--frames 5: $(cat "$work/frames.log")"
# Each EGL driver by name draws the window, and the report names its renderer.
for driver in softpipe zink; do
    "$shadelab" view --backend "egl:$driver" --frames 2 --size 64x48 >"$work/driver-frames" 2>"$work/err" \
        && grep -Eq "^2 frames at 64x48 \(phong, glfw-egl: OpenGL ES 3\.[0-9] Mesa [^)]*, $driver" "$work/driver-frames" \
        && pass || fail "view --backend egl:$driver: $(cat "$work/driver-frames" "$work/err")"
done
# --mode auto from the start, with a scripted drag (NAME*N): the first screenshot is render's
# choice; the frames line says how many predictions the chooser made while the window drew.
"$shadelab" view "$asset" --size $size --mode auto --frames 20 --keys 'S,Left*10,S' --screenshot "$work/scripted-{n}-{mode}.png" \
    >"$work/auto-frames.log" 2>&1 || fail "view --mode auto --frames: $(cat "$work/auto-frames.log")"
same "view --mode auto's first screenshot against render --mode auto" "$work/scripted-1-auto.png" "$work/render-auto2.png"
differs "Left*10 turned the camera" "$work/scripted-1-auto.png" "$work/scripted-2-auto.png"
grep -Eq '^20 frames at 400x300 \(auto, .*worst [0-9.]+ ms' "$work/auto-frames.log" &&
    grep -Eq '^auto 2: [0-9]+ predictions while drawing \(median [0-9.]+ ms, worst [0-9.]+ ms\); last choice: 1 gouraud x[0-9]+ \+ phong$' "$work/auto-frames.log" &&
    pass || fail "view --mode auto --frames 20: $(cat "$work/auto-frames.log")"

# --- the panes (issue 43): V and --panes split the window into flat, Gouraud and Phong, one
# camera, each pane render's image at the pane's size, a label band above each; < and > halve and
# double a procedural scene's segments. 720x300: three panes of 240 x (300 - 20), the band 20.
png=$source_dir/tests/support/png.py
pane() { # SHOT INDEX OUT: pane INDEX (0-based) of a 720x300 screenshot, without its band
    /usr/bin/python3 "$png" crop "$1" $(($2 * 240)) 20 240 280 "$3"
}
"$shadelab" view --procedural sphere:16 --size 720x300 --panes flat,gouraud,phong \
    --keys 'S,>,S,<,<,<,<,V,S,V,S,Esc' --screenshot "$work/panes-{n}-{mode}.png" >"$work/panes.log" 2>"$work/panes.err" ||
    fail "view --panes: $(cat "$work/panes.log" "$work/panes.err")"
for spec in sphere:16 sphere:32x16; do
    for mode in flat gouraud phong; do
        "$shadelab" render --procedural "$spec" --mode "$mode" --size 240x280 -o "$work/render-$spec-$mode.png" >/dev/null
    done
done
index=0
for mode in flat gouraud phong; do
    pane "$work/panes-1-panes.png" $index "$work/pane-$mode.png"
    same "pane $index against render --mode $mode at the pane's size" "$work/pane-$mode.png" "$work/render-sphere:16-$mode.png"
    pane "$work/panes-2-panes.png" $index "$work/pane-fine-$mode.png"
    same "pane $index after > against render sphere:32x16" "$work/pane-fine-$mode.png" "$work/render-sphere:32x16-$mode.png"
    # The band holds the label's text: light pixels on its dark grey.
    lit=$(/usr/bin/python3 "$png" count-above "$work/panes-1-panes.png" $((index * 240)) 0 240 20 200)
    [ "$lit" -gt 20 ] && pass || fail "pane $index's label band has $lit light pixels: no text"
    index=$((index + 1))
done
# The negative controls: a pane against another mode's image, the coarse pane against the fine.
differs "the flat pane against render's Gouraud" "$work/pane-flat.png" "$work/render-sphere:16-gouraud.png"
differs "the Gouraud pane before > against after" "$work/pane-gouraud.png" "$work/pane-fine-gouraud.png"
# On screen: the label bands before and after > differ (their drawing times are still the first
# frames' 0.0 ms, refreshed only after half a second: the triangle count is what changed).
/usr/bin/python3 "$png" crop "$work/panes-1-panes.png" 0 0 240 20 "$work/band-1.png"
/usr/bin/python3 "$png" crop "$work/panes-2-panes.png" 0 0 240 20 "$work/band-2.png"
! cmp -s "$work/band-1.png" "$work/band-2.png" && pass || fail "> left the label's triangle count as it was"
grep -qx '>: sphere:32x16, 960 triangles' "$work/panes.log" && grep -qx '<: sphere:4x2, 8 triangles' "$work/panes.log" &&
    pass || fail "< and > say the new spec and its triangles: $(cat "$work/panes.log")"
# The fifth < is one past the coarsest: one line, and the window goes on to V and S.
[ "$(wc -l <"$work/panes.err")" -eq 1 ] && grep -q '^shadelab: view: <: sphere:4x2 is the coarsest it goes' "$work/panes.err" &&
    pass || fail "< past the coarsest: $(cat "$work/panes.err")"
# V leaves the panes (the window is one Phong view), V again brings them back.
"$shadelab" render --procedural sphere:4x2 --size 720x300 -o "$work/render-single.png" >/dev/null
same "V: one view, as render draws the window" "$work/panes-3-phong.png" "$work/render-single.png"
[ -f "$work/panes-4-panes.png" ] && pass || fail "V again: no screenshot of the panes"
# --frames names the triangles and the panes.
"$shadelab" view --procedural sphere:16 --size 360x120 --panes gouraud,phong --frames 3 --keys '>' >"$work/panes-frames.log" 2>&1
grep -Eq '^3 frames at 360x120 \(panes, .*; 960 triangles in each of 2 panes$' "$work/panes-frames.log" &&
    pass || fail "view --panes --frames with >: $(cat "$work/panes-frames.log")"
# Bad input: a model file and the cube have no tessellation; one line each, the window goes on.
for model in "$asset" "--procedural cube"; do
    # shellcheck disable=SC2086 # the model is one or two words
    "$shadelab" view $model --size 64x48 --keys '>,S,Esc' --screenshot "$work/fixed-{n}.png" >"$work/fixed.log" 2>"$work/fixed.err"
    code=$?
    [ "$code" -eq 0 ] && [ "$(wc -l <"$work/fixed.err")" -eq 1 ] && grep -q 'no tessellation to change' "$work/fixed.err" &&
        grep -q '^screenshot: ' "$work/fixed.log" && pass || fail "> on $model: exit $code: $(cat "$work/fixed.err")"
done
"$shadelab" view --panes flat,bogus >"$work/bad.out" 2>"$work/bad.err"
code=$?
[ "$code" -eq 2 ] && [ "$(wc -l <"$work/bad.err")" -eq 1 ] && grep -q "^shadelab: --panes flat,bogus: 'bogus' is not one of" "$work/bad.err" &&
    pass || fail "--panes with a wrong mode: exit $code: $(cat "$work/bad.err")"

# E: each pane's heat map against the Phong pane, as compare's difference picture of the same
# pair (diff --heatmap of the panes read from the screenshot before E), made for the very frame S
# saves; the Phong pane's own is of identical images, so all grey (the negative control beside
# the flat pane's colours). A second E on a model file: exact draws only procedural scenes, one
# line on stderr, the error off, the window goes on.
"$shadelab" view "$asset" --size 720x300 --panes flat,gouraud,phong --keys 'S,E,S,E,S,Esc' \
    --screenshot "$work/error-{n}-{mode}.png" >"$work/error.log" 2>"$work/error.err" ||
    fail "view --panes with E: $(cat "$work/error.log" "$work/error.err")"
background=$(/usr/bin/python3 "$png" pixel "$work/error-1-panes.png" 1 21 1 1)
pane "$work/error-1-panes.png" 2 "$work/error-phong.png"
index=0
for mode in flat gouraud phong; do
    pane "$work/error-1-panes.png" $index "$work/error-$mode.png"
    "$shadelab" diff "$work/error-$mode.png" "$work/error-phong.png" --background "$background" \
        --heatmap "$work/expected-heat-$mode.png" >/dev/null 2>&1
    pane "$work/error-2-panes.png" $index "$work/heat-$mode.png"
    identical "E: the $mode pane's heat map against diff --heatmap of it and the Phong pane" \
        "$work/heat-$mode.png" "$work/expected-heat-$mode.png"
    index=$((index + 1))
done
coloured=$(/usr/bin/python3 "$png" count-coloured "$work/heat-phong.png" 0 0 240 280)
[ "$coloured" -eq 0 ] && pass || fail "E: the Phong pane against itself has $coloured coloured pixels"
coloured=$(/usr/bin/python3 "$png" count-coloured "$work/heat-flat.png" 0 0 240 280)
[ "$coloured" -gt 1000 ] && pass || fail "E: the flat pane's heat map has only $coloured coloured pixels"
[ "$(wc -l <"$work/error.err")" -eq 1 ] && grep -q '^shadelab: view: E: the exact image is drawn only for --procedural scenes' "$work/error.err" &&
    pass || fail "E against exact on a model file: $(cat "$work/error.err")"
pane "$work/error-3-panes.png" 0 "$work/after-error-flat.png"
identical "after E is off, the flat pane is drawn again" "$work/after-error-flat.png" "$work/error-flat.png"
# Against the exact image, on a procedural scene: the heat map of the pane and render's exact
# image of the same camera at the pane's size.
"$shadelab" view --procedural sphere:8 --size 360x120 --panes flat,phong --keys 'S,E,E,S,Esc' \
    --screenshot "$work/exact-{n}-{mode}.png" >"$work/exact.log" 2>&1 || fail "view E E: $(cat "$work/exact.log")"
"$shadelab" render --procedural sphere:8 --backend exact --size 180x100 -o "$work/exact-render.png" >/dev/null
/usr/bin/python3 "$png" crop "$work/exact-1-panes.png" 0 20 180 100 "$work/exact-flat.png"
/usr/bin/python3 "$png" crop "$work/exact-2-panes.png" 0 20 180 100 "$work/exact-heat.png"
background=$(/usr/bin/python3 "$png" pixel "$work/exact-1-panes.png" 1 21 1 1)
"$shadelab" diff "$work/exact-flat.png" "$work/exact-render.png" --background "$background" \
    --heatmap "$work/expected-exact-heat.png" >/dev/null 2>&1
identical "E E: the flat pane's heat map against the exact image" "$work/exact-heat.png" "$work/expected-exact-heat.png"

# U and C, the lecture's experiments: the panes equal render with --renormalize, then with
# --light-terms diffuse (C twice: ambient alone, then diffuse alone). The negative control: the
# renormalised Phong pane against the lecture's.
"$shadelab" view --procedural sphere:8 --size 720x300 --panes flat,gouraud,phong --keys 'S,U,S,U,C,C,S,Esc' \
    --screenshot "$work/lecture-{n}-{mode}.png" >"$work/lecture.log" 2>&1 || fail "view U C: $(cat "$work/lecture.log")"
index=0
for mode in flat gouraud phong; do
    "$shadelab" render --procedural sphere:8 --mode "$mode" --size 240x280 --renormalize -o "$work/render-unit-$mode.png" >/dev/null
    "$shadelab" render --procedural sphere:8 --mode "$mode" --size 240x280 --light-terms diffuse -o "$work/render-diffuse-$mode.png" >/dev/null
    pane "$work/lecture-2-panes.png" $index "$work/unit-$mode.png"
    same "U: the $mode pane against render --renormalize" "$work/unit-$mode.png" "$work/render-unit-$mode.png"
    pane "$work/lecture-3-panes.png" $index "$work/diffuse-$mode.png"
    same "C C: the $mode pane against render --light-terms diffuse" "$work/diffuse-$mode.png" "$work/render-diffuse-$mode.png"
    index=$((index + 1))
done
pane "$work/lecture-1-panes.png" 2 "$work/lecture-phong.png"
differs "U renormalises Phong's normal" "$work/unit-phong.png" "$work/lecture-phong.png"
differs "C C leaves diffuse alone" "$work/diffuse-phong.png" "$work/lecture-phong.png"
grep -qx "U: Phong's interpolated normal renormalised" "$work/lecture.log" && grep -qx 'C: diffuse only' "$work/lecture.log" &&
    pass || fail "U and C say what they did: $(cat "$work/lecture.log")"
"$shadelab" view --mode auto --light-terms specular >"$work/bad.out" 2>"$work/bad.err"
[ $? -eq 2 ] && grep -q 'leave out --renormalize and --light-terms' "$work/bad.err" && pass ||
    fail "view --mode auto --light-terms: $(cat "$work/bad.err")"

# An auto pane (--panes ...,auto): render --mode auto's choice for the same camera at the pane's
# size; with E its heat map against the Phong pane within the budget (no band past 2 steps); the
# negative control: the Gouraud pane's is not.
"$shadelab" view --procedural sphere:16 --size 720x300 --panes gouraud,phong,auto --keys 'S,E,S,Esc' \
    --screenshot "$work/autopane-{n}.png" >"$work/autopane.log" 2>&1 || fail "view --panes ...,auto: $(cat "$work/autopane.log")"
"$shadelab" render --procedural sphere:16 --mode auto --size 240x280 -o "$work/render-autopane.png" >/dev/null
pane "$work/autopane-1.png" 2 "$work/autopane.png"
same "the auto pane against render --mode auto at the pane's size" "$work/autopane.png" "$work/render-autopane.png"
pane "$work/autopane-1.png" 1 "$work/autopane-phong.png"
within "the auto pane within 2 steps of the Phong pane" 2 "$work/autopane.png" "$work/autopane-phong.png"
pane "$work/autopane-1.png" 0 "$work/autopane-gouraud.png"
over "the Gouraud pane is not within 2 steps of Phong" 2 "$work/autopane-gouraud.png" "$work/autopane-phong.png"
grep -Eq '^screenshot: .*autopane-1.png \(auto 2: .+ triangles drawn\)$' "$work/autopane.log" &&
    pass || fail "S names the auto pane's choice: $(cat "$work/autopane.log")"
"$shadelab" view --panes phong,auto --interpolation screen >"$work/bad.out" 2>"$work/bad.err"
[ $? -eq 2 ] && grep -q 'with --interpolation screen no candidate converges' "$work/bad.err" && pass ||
    fail "view --panes ...,auto --interpolation screen: $(cat "$work/bad.err")"

# --- fewer triangles as the camera zooms (issue 40, docs/auto.md "Fewer triangles"): a fine
# torus, procedural and as a file, in auto, zoomed out and in by keys; at each camera the auto
# screenshot is within 2 steps of the Phong one and drawn with fewer triangles than the mesh.
# The negative control: a screenshot against another camera's Phong is over the budget.
"$(dirname "$shadelab")/shadelab-make-assets" --procedural torus:256 "$work/files" >/dev/null ||
    fail "shadelab-make-assets --procedural torus:256"
for model in "--procedural torus:256" "$work/files/torus-256.gltf"; do
    # shellcheck disable=SC2086 # the model is one or two words
    "$shadelab" view $model --size 400x300 --mode auto --frames 60 \
        --keys 'S,3,S,A,PgDn*6,S,3,S,A,PgUp*12,S,3,S' --screenshot "$work/fewer-{n}-{mode}.png" \
        >"$work/fewer.log" 2>&1 || fail "view $model --mode auto zoomed: $(cat "$work/fewer.log")"
    for n in 1 3 5; do
        within "$model zoom $n: auto within 2 steps of Phong" 2 "$work/fewer-$n-auto.png" "$work/fewer-$((n + 1))-phong.png"
    done
    over "$model: the first camera's auto against the zoomed-out Phong" 2 "$work/fewer-1-auto.png" "$work/fewer-4-phong.png"
    drawn=$(sed -nE 's/^screenshot: .* \(auto 2: .*, ([0-9]+) of 65536 triangles drawn\)$/\1/p' "$work/fewer.log")
    [ "$(wc -l <<<"$drawn")" -eq 3 ] && [ "$(sort -n <<<"$drawn" | tail -1)" -lt 65536 ] && pass ||
        fail "$model: each auto screenshot drawn with fewer triangles than the mesh: $(grep '^screenshot' "$work/fewer.log" | tr '\n' ' ')"
done

verdict "window tests"
