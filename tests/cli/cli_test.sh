#!/usr/bin/env bash
# shadelab as a user runs it: the binary, its exit codes, its one-line errors, its files.
# Usage: cli_test.sh SHADELAB_BINARY SOURCE_DIR
set -u
shadelab=$1
source_dir=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# No calibration of the machine's user decides what --mode auto draws here (choice/cost_file.h).
export XDG_CONFIG_HOME="$work/config"
unset SHADELAB_COST_MODEL
# shellcheck source-path=SCRIPTDIR source=../support/harness.sh
source "$(dirname "${BASH_SOURCE[0]}")/../support/harness.sh"

runner=() # a command to run shadelab under (prlimit), for expect_error
# expect_error CODE OPTION_OR_FILE_TEXT -- ARGS...: exit code CODE, exactly one stderr line that
# contains the text, nothing on stdout.
expect_error() {
    local code=$1 text=$2
    shift 3
    # A minute is hundreds of times what an error takes: past it, shadelab hangs (124).
    timeout -k 5 60 "${runner[@]}" "$shadelab" "$@" >"$work/out" 2>"$work/err"
    local got=$?
    local lines
    lines=$(wc -l <"$work/err")
    if [ "$got" -eq 124 ] || [ "$got" -eq 137 ]; then
        fail "shadelab $*: hung (killed after 60 s)"
    elif [ "$got" -ne "$code" ]; then
        fail "shadelab $*: exit $got, expected $code ($(cat "$work/err"))"
    elif [ "$lines" -ne 1 ]; then
        fail "shadelab $*: $lines stderr lines, expected 1: $(cat "$work/err")"
    elif ! grep -qF -- "$text" "$work/err"; then
        fail "shadelab $*: stderr does not mention '$text': $(cat "$work/err")"
    elif [ -s "$work/out" ]; then
        fail "shadelab $*: wrote to stdout on error: $(cat "$work/out")"
    else
        pass
    fi
}

is_png() { [ "$(head -c 8 "$1" | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ]; }

# --- help --------------------------------------------------------------------------------
"$shadelab" --help >"$work/help" 2>&1 && grep -q render "$work/help" && pass || fail "--help"
"$shadelab" render --help >"$work/help" 2>&1 && grep -q -- "--mode" "$work/help" && pass \
    || fail "render --help"

# --- the conventions of packaged tools: version, help, typos, the last option wins ------------
version_re='^shadelab [0-9]+\.[0-9]+\.[0-9]+( \(git [0-9a-f]{12}(, modified)?\))?$'
for flag in --version -V; do
    "$shadelab" $flag >"$work/out" 2>"$work/err" && [ "$(wc -l <"$work/out")" -eq 1 ] \
        && grep -Eq "$version_re" "$work/out" && [ ! -s "$work/err" ] && pass \
        || fail "shadelab $flag: $(cat "$work/out" "$work/err")"
done
# Built from this checkout, the version names its commit (where git is there to ask).
if command -v git >/dev/null && commit=$(git -c safe.directory='*' -C "$source_dir" rev-parse --short=12 HEAD 2>/dev/null); then
    grep -q "(git $commit" "$work/out" && pass || fail "--version does not name commit $commit: $(cat "$work/out")"
fi
"$shadelab" help >"$work/help-cmd" 2>&1 && "$shadelab" --help >"$work/help-flag" 2>&1 \
    && cmp -s "$work/help-cmd" "$work/help-flag" && grep -q "^  info" "$work/help-cmd" && pass \
    || fail "shadelab help differs from --help (or lists no info command)"
"$shadelab" help compare >"$work/help-cmd" 2>&1 && "$shadelab" compare --help >"$work/help-flag" 2>&1 \
    && cmp -s "$work/help-cmd" "$work/help-flag" && pass || fail "shadelab help compare differs from compare --help"
# Usage names the program, not the path it was started by.
ln -s "$(readlink -f "$shadelab")" "$work/renamed-binary"
"$work/renamed-binary" render --help | grep -q "^Usage: shadelab render " && pass \
    || fail "usage line: $("$work/renamed-binary" render --help | grep Usage)"
expect_error 2 "'rendr' is not a shadelab command; did you mean 'render'? (see shadelab help)" -- rendr
expect_error 2 "help: 'rendr' is not a shadelab command; did you mean 'render'?" -- help rendr
expect_error 2 "name a command: render, compare, diff, view, bench, calibrate, suite, info, help or completion" --
expect_error 2 "render: unknown option '--sizee'; did you mean '--size'? (see shadelab help render)" -- render -o "$work/x.png" --sizee 8x8
expect_error 2 "view: unknown option '--samples' (see shadelab help view)" -- view --samples 4
expect_error 2 "--samples 8: only the exact backend takes samples, and --backend egl does not draw with it" -- render -o "$work/x.png" --samples 8
expect_error 2 "--reference-precision half: only the cpu backend has it" -- compare --backend egl --against osmesa --reference-precision half
# The last of a repeated option wins, as with GNU tools: 16x12, not 8x8, in b.png, not a.png.
png_size() { od -An -tu1 -j16 -N8 "$1" | awk '{print ($1*16777216+$2*65536+$3*256+$4) "x" ($5*16777216+$6*65536+$7*256+$8)}'; }
if "$shadelab" render -o "$work/a.png" --size 8x8 --mode flat -o "$work/b.png" --size 16x12 --mode phong >/dev/null 2>"$work/err"; then
    [ ! -e "$work/a.png" ] && [ "$(png_size "$work/b.png")" = "16x12" ] && pass \
        || fail "repeated options: a.png $( [ -e "$work/a.png" ] && echo exists || echo absent), b.png $(png_size "$work/b.png")"
else
    fail "repeated options were refused: $(cat "$work/err")"
fi
# info: every backend with its driver's strings, as eglinfo prints them; --json for scripts.
if "$shadelab" info >"$work/info" 2>"$work/err"; then
    grep -q "^egl: available$" "$work/info" && grep -Eq "^    GL_RENDERER: +llvmpipe" "$work/info" \
        && grep -Eq "^    EGL_VERSION: +1\.[0-9]" "$work/info" && grep -q "^cpu: available$" "$work/info" \
        && grep -q "^Mesa shader cache: " "$work/info" && grep -Eq "^    OpenImageIO: +[0-9]" "$work/info" \
        && head -1 "$work/info" | grep -Eq "$version_re" && pass || fail "info: $(cat "$work/info")"
else
    fail "info failed: $(cat "$work/err")"
fi
# Each of Mesa's software drivers asked for by name (issue 41's first part): its GL_RENDERER is
# its own, whatever GALLIUM_DRIVER says for the process; egl alone follows the environment (the
# negative control: there softpipe is not llvmpipe).
renderer_of() { awk -v section="$2:" '$1 == section { on = 1; next } /^[^ ]/ { on = 0 } on && $1 == "GL_RENDERER:" { $1 = ""; sub(/^ /, ""); print; exit }' "$1"; }
GALLIUM_DRIVER=softpipe "$shadelab" info >"$work/drivers" 2>"$work/err" || fail "info with GALLIUM_DRIVER: $(cat "$work/err")"
[[ "$(renderer_of "$work/drivers" egl:llvmpipe)" == llvmpipe* ]] && [ "$(renderer_of "$work/drivers" egl:softpipe)" = softpipe ] \
    && [[ "$(renderer_of "$work/drivers" egl:zink)" == "zink ("* ]] && [ "$(renderer_of "$work/drivers" egl)" = softpipe ] \
    && pass || fail "each driver by name: $(grep -A2 '^egl' "$work/drivers" | tr '\n' ' ')"
# The driver as part of the backend name, in every command (issue 41): two drivers compared in
# one command, each side naming its own renderer; a misspelt driver refused in one line.
if "$shadelab" compare --backend egl:llvmpipe --against egl:softpipe --size 64x48 >"$work/drivers-compare" 2>"$work/err"; then
    grep -Eq "^drawn by: egl:llvmpipe: OpenGL ES .*llvmpipe.*; against: egl:softpipe: OpenGL ES .*, softpipe$" "$work/drivers-compare" \
        && grep -q "^phong: egl:llvmpipe against egl:softpipe$" "$work/drivers-compare" \
        && pass || fail "compare of two drivers: $(cat "$work/drivers-compare")"
else
    fail "compare of two drivers failed: $(cat "$work/err" "$work/drivers-compare")"
fi
"$shadelab" render --backend egl:zink --size 64x48 -o "$work/zink.png" 2>"$work/err" && [ -s "$work/zink.png" ] \
    && pass || fail "render on egl:zink: $(cat "$work/err")"
expect_error 2 "did you mean 'egl:softpipe'?" -- render --backend egl:softpip -o "$work/never.png"
expect_error 2 "at most two of egl, egl:llvmpipe, egl:softpipe and egl:zink in one run" -- \
    bench --backends egl,egl:softpipe,egl:zink --out "$work/never-bench"
# A suite expands over drivers like any backend; one worker draws all three (two EGL displays
# at a time: the third closes the least recently used).
cat >"$work/drivers.toml" <<'TOML'
[defaults]
modes = ["phong"]
sizes = ["64x48"]
backends = ["egl:llvmpipe", "egl:softpipe", "egl:zink"]

[[models]]
procedural = "sphere:8"
TOML
if "$shadelab" suite run "$work/drivers.toml" --out "$work/drivers-suite" -j 1 >"$work/suite-out" 2>"$work/err"; then
    for driver in llvmpipe softpipe zink; do
        grep -q "^sphere-8/phong/egl-$driver/64x48/default,pass," "$work/drivers-suite/results.csv" || { fail "suite over drivers: no pass for $driver: $(cat "$work/drivers-suite/results.csv")"; break; }
    done && pass
else
    fail "suite over drivers failed: $(cat "$work/err" "$work/suite-out")"
fi
# --lights N: the one light as N in a ring (the bench's lights study, a suite key): another image,
# and a count out of range refused in one line.
"$shadelab" render --size 64x48 --lights 4 -o "$work/lights4.png" 2>"$work/err" \
    && "$shadelab" render --size 64x48 -o "$work/lights1.png" 2>>"$work/err" \
    && ! cmp -s "$work/lights4.png" "$work/lights1.png" && pass || fail "--lights 4 drew the same image: $(cat "$work/err")"
expect_error 2 "--lights 17: must be between 1 and 16" -- render --lights 17 -o "$work/never.png"
# The lecture's experiments (view's U and C): each drawn by the GPU as the CPU reference computes
# it, on every GPU backend, in every mode; each another image than the lecture's Phong.
for experiment in --renormalize "--light-terms ambient" "--light-terms diffuse" "--light-terms specular,ambient"; do
    for backend in egl osmesa; do
        # shellcheck disable=SC2086 # the experiment is one or two words
        "$shadelab" compare --procedural sphere:8 --size 96x72 --mode all --backend "$backend" $experiment \
            >"$work/experiment.out" 2>&1 && pass || fail "compare $experiment on $backend: $(tail -3 "$work/experiment.out")"
    done
    # shellcheck disable=SC2086
    "$shadelab" render --procedural sphere:8 --size 96x72 $experiment -o "$work/experiment.png" >/dev/null 2>"$work/err" \
        && "$shadelab" render --procedural sphere:8 --size 96x72 -o "$work/lecture.png" >/dev/null 2>>"$work/err" \
        && ! cmp -s "$work/experiment.png" "$work/lecture.png" && pass || fail "$experiment drew the lecture's image: $(cat "$work/err")"
done
expect_error 2 "--light-terms 'ambient,glow': 'glow' is not one of ambient, diffuse or specular" -- \
    render --light-terms ambient,glow -o "$work/never.png"
expect_error 2 "--mode auto: the budget is measured against the lecture's Phong" -- render --mode auto --renormalize -o "$work/never.png"
MESA_SHADER_CACHE_DISABLE=true "$shadelab" info | grep -q "^Mesa shader cache: off (MESA_SHADER_CACHE_DISABLE=true)$" \
    && pass || fail "info does not see the shader cache turned off"
MESA_SHADER_CACHE_DIR="$work/cache" "$shadelab" info | grep -qF "Mesa shader cache: $work/cache/mesa_shader_cache (from MESA_SHADER_CACHE_DIR)" \
    && pass || fail "info does not follow MESA_SHADER_CACHE_DIR"
"$shadelab" info --json >"$work/info.json" 2>"$work/err" && head -c1 "$work/info.json" | grep -q "{" \
    && grep -q '"GL_RENDERER": "llvmpipe' "$work/info.json" && grep -q '"version": "[0-9]' "$work/info.json" \
    && pass || fail "info --json: $(head -c 400 "$work/info.json") $(cat "$work/err")"

# --- the default scene, all three modes ----------------------------------------------------
if "$shadelab" render --mode all -o "$work/new/default.png" --size 160x120 >"$work/out" 2>"$work/err"; then
    for mode in flat gouraud phong; do
        if is_png "$work/new/default-$mode.png" && grep -qF "default-$mode.png" "$work/out"; then pass
        else fail "--mode all did not write default-$mode.png"; fi
    done
    cmp -s "$work/new/default-gouraud.png" "$work/new/default-phong.png" \
        && fail "gouraud and phong images are identical" || pass
else
    fail "render --mode all failed: $(cat "$work/err")"
fi
[ -z "$(ls -A "$work/new" | grep -v '^default-\(flat\|gouraud\|phong\)\.png$')" ] && pass \
    || fail "stray files left: $(ls -A "$work/new")"

# --- every committed asset, both backends ---------------------------------------------------
backends="egl"
"$shadelab" render --backend osmesa -o "$work/probe.png" --size 8x8 >/dev/null 2>&1 && backends="egl osmesa"
for asset in "$source_dir"/assets/*.gltf; do
    for backend in $backends; do
        name=$(basename "$asset" .gltf)
        if "$shadelab" render "$asset" --backend "$backend" --size 96x72 -o "$work/$name-$backend.png" \
            >/dev/null 2>"$work/err" && is_png "$work/$name-$backend.png" && [ ! -s "$work/err" ]; then pass
        else fail "render $name on $backend: $(cat "$work/err")"; fi
    done
done

# --- a real glTF made by someone else (Khronos sample, Debian's assimp-testmodels) ----------
box=/usr/share/assimp/models/glTF2/BoxTextured-glTF/BoxTextured.gltf
if [ -f "$box" ]; then
    "$shadelab" render "$box" --size 96x72 -o "$work/box.png" >/dev/null 2>"$work/err" \
        && is_png "$work/box.png" && pass || fail "BoxTextured: $(cat "$work/err")"
else
    fail "$box is missing: cmake/setup.sh installs assimp-testmodels"
fi
# Others' files that shadelab cannot draw fully, in its words: one warning per unsupported
# extension (TextureTransformTest uses KHR_texture_transform on six textures), glTF 1.0 named.
models=/usr/share/assimp/models
"$shadelab" render "$models/glTF2/textureTransform/TextureTransformTest.gltf" --size 64x48 -o "$work/tt.png" \
    >/dev/null 2>"$work/err" && [ "$(wc -l <"$work/err")" -eq 1 ] \
    && grep -qF "extension KHR_texture_transform is not supported, ignored (on the base colour texture of materials 0, 1, 2, 3, 4, 5)" "$work/err" \
    && pass || fail "TextureTransformTest's warnings: $(cat "$work/err")"
expect_error 2 "CesiumMilkTruck.gltf: /asset/version: glTF 1 (written as a number, as glTF 1.0 exporters did): shadelab reads glTF 2.0" \
    -- render "$models/glTF/CesiumMilkTruck/CesiumMilkTruck.gltf" -o "$work/x.png"

# --- errors: one line, exit 2, no file written, nothing destroyed ----------------------------
expect_error 2 "$work/missing.gltf: no such file" -- render "$work/missing.gltf" -o "$work/e1.png"
[ -e "$work/e1.png" ] && fail "a PNG was written for a missing model" || pass

echo '{ "asset": ' >"$work/broken.gltf"
expect_error 2 "$work/broken.gltf" -- render "$work/broken.gltf" -o "$work/e2.png"
[ -e "$work/e2.png" ] && fail "a PNG was written for a broken model" || pass

printf 'precious' >"$work/keep.png"
expect_error 2 "no such file" -- render "$work/missing.gltf" -o "$work/keep.png"
[ "$(cat "$work/keep.png")" = precious ] && pass || fail "an existing output was destroyed"

expect_error 2 "--size '0x5'" -- render -o "$work/e3.png" --size 0x5
expect_error 2 "--size 'big'" -- render -o "$work/e3.png" --size big
expect_error 2 "--mode" -- render -o "$work/e3.png" --mode banana
expect_error 2 "--eye '1,2'" -- render -o "$work/e3.png" --eye 1,2
expect_error 2 "--light 'a,b,c'" -- render -o "$work/e3.png" --light a,b,c
expect_error 2 "--shininess -1" -- render -o "$work/e3.png" --shininess -1
expect_error 2 "--backend" -- render -o "$work/e3.png" --backend vulkan
expect_error 2 "must be a .png file" -- render -o "$work/e3.jpg"
expect_error 2 "--output is required" -- render
expect_error 2 "--camera 0: the scene has 0 camera(s)" -- render -o "$work/e3.png" --camera 0
expect_error 2 "--size 100000x2: larger than shadelab's limit of 16384 pixels a side" -- render -o "$work/e3.png" --size 100000x2
# The same limits on every backend (the cpu backend's memory grows with the size too).
for backend in egl cpu exact; do
    expect_error 2 "--size 100000x2: larger than shadelab's limit" -- render -o "$work/e3.png" --size 100000x2 --backend $backend
    expect_error 2 "--size 9000x9000: 81000000 pixels, more than shadelab's limit of 67108864" -- render -o "$work/e3.png" --size 9000x9000 --backend $backend
done
[ -e "$work/e3.png" ] && fail "a PNG was written for a bad option" || pass

# --- interrupted: nothing half-written, nothing destroyed -------------------------------------
# A render over an existing PNG is stopped by a signal at start-up and in the middle of its PNG
# write (2048x2048 makes the write last long enough to be seen: the signal is sent once the
# temporary exists). Afterwards the target is either the old file, byte for byte, or the
# complete new one, and no temporary remains, except after SIGKILL, which cannot be caught:
# then the next write of that target removes it (core/image_io.h). env --default-signal undoes
# the SIG_IGN a script gives the SIGINT of its background jobs, so SIGINT acts as Ctrl-C does.
int_dir="$work/interrupt"
mkdir -p "$int_dir"
big=(render --size 2048x2048)
"$shadelab" render --size 64x48 -o "$int_dir/old.png" >/dev/null 2>&1
"$shadelab" "${big[@]}" -o "$int_dir/full.png" >/dev/null 2>&1
comm=$(basename "$shadelab" | cut -c1-15) # the process's name once exec'd, as /proc shows it
temporaries() { compgen -G "$int_dir/.keep.png.*.tmp"; }
# interrupt SIGNAL start|write [env options]: sets $code, $hit (the temporary was seen before
# the signal was sent).
interrupt() {
    local signal=$1 moment=$2 f
    shift 2
    rm -f "$int_dir"/.keep.png.*.tmp # each case on its own
    cp "$int_dir/old.png" "$int_dir/keep.png"
    env "$@" "$shadelab" "${big[@]}" -o "$int_dir/keep.png" >/dev/null 2>&1 &
    local pid=$!
    # Until env has exec'd shadelab, the child is a copy of this shell, traps and all.
    while kill -0 "$pid" 2>/dev/null && [ "$(cat /proc/$pid/comm 2>/dev/null)" != "$comm" ]; do :; done
    hit=0
    if [ "$moment" = write ]; then
        while [ $hit -eq 0 ] && kill -0 "$pid" 2>/dev/null; do
            for f in "$int_dir"/.keep.png."$pid".*.tmp; do [ -e "$f" ] && hit=1; done
        done
    else
        sleep 0.2
    fi
    kill -s "$signal" "$pid" 2>/dev/null
    wait "$pid" 2>/dev/null
    code=$?
}
# intact_or_complete WHAT: the target is the old file or the finished render.
intact_or_complete() {
    if cmp -s "$int_dir/keep.png" "$int_dir/old.png" || cmp -s "$int_dir/keep.png" "$int_dir/full.png"; then pass
    else fail "$1: the target is neither the old PNG nor the complete new one"; fi
}
declare -A signal_code=([TERM]=143 [INT]=130 [HUP]=129 [KILL]=137)
for signal in TERM INT HUP KILL; do
    for moment in start write; do
        what="SIG$signal at $moment"
        # A signal that lands after the rename (the write was missed: the render exits 0, or the
        # signal kills it between the rename and its exit, with the new file in place) proves
        # nothing: again. (Since issue 18 a render exits within milliseconds of its rename.)
        for attempt in 1 2 3 4 5; do
            interrupt "$signal" "$moment" --default-signal=INT,TERM,HUP
            missed=0
            [ "$code" -eq 0 ] && missed=1
            [ "$moment" = write ] && cmp -s "$int_dir/keep.png" "$int_dir/full.png" && missed=1
            [ "$missed" -eq 1 ] || break
        done
        [ "$code" -eq "${signal_code[$signal]}" ] && pass || fail "$what: exit $code, expected ${signal_code[$signal]}"
        [ "$moment" = start ] || [ $hit -eq 1 ] && pass || fail "$what: the temporary was never seen"
        intact_or_complete "$what"
        cmp -s "$int_dir/keep.png" "$int_dir/old.png" && pass || fail "$what: the old PNG was replaced"
        if [ "$signal" = KILL ] && [ "$moment" = write ]; then
            [ -n "$(temporaries)" ] && pass || fail "$what: no temporary left, so the write was not hit"
            "$shadelab" render --size 64x48 --light -3,3,1 -o "$int_dir/keep.png" >/dev/null 2>&1 \
                && is_png "$int_dir/keep.png" && ! cmp -s "$int_dir/keep.png" "$int_dir/old.png" && pass \
                || fail "$what: the next render of the target failed"
            [ -z "$(temporaries)" ] && pass || fail "$what: the next write left the stale temporary: $(temporaries)"
        else
            [ -z "$(temporaries)" ] && pass || fail "$what: a temporary remains: $(temporaries)"
        fi
    done
done
# An ignored signal stays ignored (nohup): the render finishes and replaces the target whole.
interrupt HUP write --ignore-signal=HUP
[ "$code" -eq 0 ] && cmp -s "$int_dir/keep.png" "$int_dir/full.png" && [ -z "$(temporaries)" ] && pass \
    || fail "SIGHUP ignored: exit $code, the target must be the complete new PNG, no temporary"
[ "$(ls -A "$int_dir" | sort | tr '\n' ' ')" = "full.png keep.png old.png " ] && pass \
    || fail "interrupted renders left files behind: $(ls -A "$int_dir")"

# --- --shaders DIR: an edited copy of shaders/ is used without rebuilding ----------------------
mkdir -p "$work/shaders"
cp "$source_dir"/shaders/* "$work/shaders/"
"$shadelab" render -o "$work/builtin.png" --size 64x48 >/dev/null 2>&1
"$shadelab" render -o "$work/copy.png" --size 64x48 --shaders "$work/shaders" >/dev/null 2>&1
cmp -s "$work/builtin.png" "$work/copy.png" && pass || fail "an unedited copy of shaders/ renders differently"
sed -i 's/vec3 weighting = uAmbientLightColor;/vec3 weighting = 4.0 * uAmbientLightColor;/' "$work/shaders/lighting.glsl"
"$shadelab" render -o "$work/edited.png" --size 64x48 --shaders "$work/shaders" >/dev/null 2>&1
cmp -s "$work/builtin.png" "$work/edited.png" && fail "an edited shader made no difference" || pass
line=$(grep -n 'float diffuseLightWeighting' "$work/shaders/lighting.glsl" | cut -d: -f1)
sed -i 's/max(dot(normalEye, vectorToLightSource), 0.0)/max(dot(normalEye, undeclaredThing), 0.0)/' \
    "$work/shaders/lighting.glsl"
expect_error 2 "$work/shaders/lighting.glsl:$line(" -- render -o "$work/e4.png" --shaders "$work/shaders"
grep -qF "undeclaredThing" "$work/err" && pass || fail "the driver's message is not reported: $(cat "$work/err")"
expect_error 2 "--shaders $work/nowhere: not a folder" -- render -o "$work/e4.png" --shaders "$work/nowhere"
[ -e "$work/e4.png" ] && fail "a PNG was written for a broken shader" || pass

# --- diff: idiff's thresholds and exit codes -------------------------------------------------
"$shadelab" render -o "$work/d1.png" --size 80x60 >/dev/null 2>&1
"$shadelab" render -o "$work/d2.png" --size 80x60 --light -3,3,1 >/dev/null 2>&1
"$shadelab" diff "$work/d1.png" "$work/d1.png" >"$work/out" 2>&1 && grep -q "result: PASS" "$work/out" \
    && pass || fail "diff of an image with itself: $(cat "$work/out")"
"$shadelab" diff "$work/d1.png" "$work/d2.png" --heatmap "$work/heat.png" >"$work/out" 2>&1
[ $? -eq 1 ] && grep -q "result: FAILURE" "$work/out" && is_png "$work/heat.png" && pass \
    || fail "diff of different images must exit 1 and write the heatmap: $(cat "$work/out")"
"$shadelab" diff "$work/d1.png" "$work/d2.png" --fail 1 --json >"$work/out" 2>&1 \
    && grep -q '"failing_pixels": 0,' "$work/out" && grep -q '"result": "WARNING"' "$work/out" && pass \
    || fail "diff --fail 1 --json (within tolerance, with warnings: exit 0): $(cat "$work/out")"
"$shadelab" render -o "$work/d3.png" --size 40x30 >/dev/null 2>&1
expect_error 2 "cannot compare images of different sizes" -- diff "$work/d1.png" "$work/d3.png"
expect_error 2 "$work/none.png: no such file" -- diff "$work/d1.png" "$work/none.png"
expect_error 2 "--fail 'x'" -- diff "$work/d1.png" "$work/d1.png" --fail x

# --- compare: GPU against the CPU reference ----------------------------------------------------
"$shadelab" compare --mode all --size 120x90 --heatmap "$work/cmp.png" >"$work/out" 2>&1 \
    && [ "$(grep -c 'result: ' "$work/out")" -eq 3 ] && ! grep -q FAILURE "$work/out" \
    && is_png "$work/cmp-phong.png" && pass || fail "compare --mode all: $(cat "$work/out")"
"$shadelab" compare "$source_dir/assets/torus.gltf" --size 120x90 --json >"$work/out" 2>&1 \
    && grep -q '"coverage": {"only_first": 0' "$work/out" && pass || fail "compare --json: $(cat "$work/out")"
"$shadelab" render --backend cpu -o "$work/cpu.png" --size 120x90 >/dev/null 2>&1 && is_png "$work/cpu.png" \
    && pass || fail "render --backend cpu"
expect_error 2 "--against egl: compares egl with itself" -- compare --against egl
expect_error 2 "$work/missing.gltf: no such file" -- compare "$work/missing.gltf"

# --- --mode auto: the cheapest drawing within --max-error of Phong (docs/auto.md) ----------------
"$shadelab" render --mode auto --size 160x120 -o "$work/auto.png" --explain --verify >"$work/out" 2>&1 \
    && is_png "$work/auto.png" && grep -q "^wrote $work/auto.png" "$work/out" \
    && grep -q "^auto, within 2 steps of phong on egl: " "$work/out" && grep -q "^primitive  *triangles" "$work/out" \
    && grep -q "^verify: every primitive within 2 steps of phong on egl" "$work/out" \
    && grep -q "predicted in .* ms, nothing drawn to decide" "$work/out" \
    && grep -q "^verify: predicted .* the oracle chose " "$work/out" && pass \
    || fail "render --mode auto --explain --verify: $(cat "$work/out")"
"$shadelab" render --mode auto --oracle --size 160x120 -o "$work/auto.png" --explain >"$work/out" 2>&1 \
    && grep -q "images drawn to decide in" "$work/out" && grep -q "^primitive .* largest " "$work/out" && pass \
    || fail "render --mode auto --oracle --explain: $(cat "$work/out")"
"$shadelab" render --mode auto --max-error 0 --size 160x120 -o "$work/auto0.png" --explain >"$work/out" 2>&1 \
    && grep -q "E = 0 is phong itself, nothing to decide" "$work/out" && pass \
    || fail "render --mode auto --max-error 0 --explain: $(cat "$work/out")"
[ ! -e "$work/auto-flat.png" ] && pass || fail "render --mode auto wrote a file per mode"
"$shadelab" compare --mode auto --size 160x120 --max-error 4 --against osmesa >"$work/out" 2>&1 \
    && grep -q "^auto: egl against osmesa" "$work/out" && grep -q "result: PASS" "$work/out" && pass \
    || fail "compare --mode auto --against osmesa: $(cat "$work/out")"
expect_error 2 "--max-error 3: only --mode auto takes an error budget" -- render -o "$work/x.png" --max-error 3
expect_error 2 "--explain: only --mode auto" -- render -o "$work/x.png" --mode phong --explain
expect_error 2 "--verify: only --mode auto" -- compare --mode all --verify
expect_error 2 "--oracle: only --mode auto makes a choice" -- render -o "$work/x.png" --mode phong --oracle
expect_error 2 "--json: only --mode auto" -- render -o "$work/x.png" --json
expect_error 2 "--max-error 256: must be between 0 and 255" -- render -o "$work/x.png" --mode auto --max-error 256
expect_error 2 "--max-error -1: must be between 0 and 255" -- render -o "$work/x.png" --mode auto --max-error=-1
expect_error 2 "--mode auto: the exact backend" -- render -o "$work/x.png" --mode auto --backend exact --procedural sphere:8
expect_error 2 "--mode auto: the exact backend" -- compare --mode auto --against exact --procedural sphere:8
expect_error 2 "--mode auto: with --interpolation screen" -- render -o "$work/x.png" --mode auto --interpolation screen
expect_error 2 "--mode auto: the budget is measured against Phong at highp" -- render -o "$work/x.png" --mode auto --precision mediump
expect_error 2 "--reference-precision half is mediump's emulation" -- render -o "$work/x.png" --mode auto --backend cpu --reference-precision half
# --- calibrate: the cost model fitted here, written where --mode auto finds it -------------------
"$shadelab" calibrate --quick --no-progress >"$work/out" 2>"$work/err" \
    && grep -q "^wrote $work/config/shadelab/cost-model.json$" "$work/out" \
    && grep -q "^egl: .*llvmpipe.*, [0-9]* rasteriser threads" "$work/out" && grep -q "^  phong.half  *" "$work/out" \
    && grep -q '"format": "shadelab-cost-model"' "$work/config/shadelab/cost-model.json" && pass \
    || fail "calibrate --quick: $(cat "$work/out" "$work/err")"
"$shadelab" render --mode auto --size 160x120 -o "$work/auto.png" --explain >"$work/out" 2>"$work/err" \
    && grep -q "cost model: calibrated: $work/config/shadelab/cost-model.json (" "$work/out" && [ ! -s "$work/err" ] \
    && pass || fail "render --mode auto with a calibration: $(cat "$work/out" "$work/err")"
# Fitted for another thread count: a warning naming the file, and the shipped model decides.
LP_NUM_THREADS=7 "$shadelab" render --mode auto --size 160x120 -o "$work/auto.png" --explain >"$work/out" 2>"$work/err" \
    && grep -q "cost model: shipped" "$work/out" && [ "$(wc -l <"$work/err")" -eq 1 ] \
    && grep -q "^shadelab: warning: $work/config/shadelab/cost-model.json: its egl model was fitted on .* with [0-9]* rasteriser threads, this is .* with 7" "$work/err" \
    && pass || fail "render --mode auto, calibrated for other threads: $(cat "$work/out" "$work/err")"
printf '{"format": "shadelab-cost-model", "version": 1, "models": [' >"$work/broken-cost.json"
SHADELAB_COST_MODEL=$work/broken-cost.json "$shadelab" render --mode auto --size 160x120 -o "$work/auto.png" --json \
    >"$work/out" 2>"$work/err" && grep -q '"cost_model": *"shipped"' "$work/out" \
    && grep -q "^shadelab: warning: $work/broken-cost.json: .*the shipped cost model decides" "$work/err" && pass \
    || fail "render --mode auto with a broken cost model: $(cat "$work/err")"
# A broken file is refused before anything is measured, and left as it was.
cp "$work/broken-cost.json" "$work/broken-copy.json"
expect_error 2 "$work/broken-cost.json: " -- calibrate --quick --no-progress -o "$work/broken-cost.json"
cmp -s "$work/broken-cost.json" "$work/broken-copy.json" && pass || fail "calibrate changed a file it could not read"
expect_error 2 "--backends: the exact backend draws no triangles" -- calibrate --backends exact -o "$work/c.json"
expect_error 2 "--backends" -- calibrate --backends vulkan -o "$work/c.json"
[ ! -e "$work/c.json" ] && pass || fail "a refused calibrate wrote $work/c.json"
"$shadelab" calibrate --quick --no-progress --backends cpu --json -o "$work/cpu-cost.json" >"$work/out" 2>&1 \
    && grep -q '"backend": "cpu"' "$work/out" && grep -q '"measured_ms"' "$work/out" \
    && grep -q '"backend": "cpu"' "$work/cpu-cost.json" && pass || fail "calibrate --backends cpu --json: $(head -5 "$work/out")"
# view takes --mode auto and --max-error (A uses it whatever the mode); its refusals come
# before a window opens, as render's do.
expect_error 2 "--mode auto: with --interpolation screen" -- view --mode auto --interpolation screen
expect_error 2 "--mode auto: the budget is measured against Phong at highp" -- view --mode auto --precision mediump
expect_error 2 "--max-error 256: must be between 0 and 255" -- view --max-error 256
expect_error 2 "--keys 'Left*0': 'Left*0' must be NAME*N with N from 1 to 1000000" -- view --keys 'Left*0'
expect_error 2 "--explain" -- view --mode auto --explain
[ ! -e "$work/x.png" ] && pass || fail "a refused --mode auto wrote $work/x.png"

# --- paths that are not regular files: refused on their type, before anything opens them -------
# (open() on a FIFO blocks until a writer comes: these hung before.)
mkdir -p "$work/odd"
mkfifo "$work/odd/fifo.gltf" "$work/odd/fifo.png"
mkdir "$work/odd/folder.gltf"
expect_error 2 "$work/odd/fifo.gltf: is a FIFO, not a regular file" -- render "$work/odd/fifo.gltf" -o "$work/e5.png"
expect_error 2 "$work/odd/folder.gltf: is a folder, not a regular file" -- render "$work/odd/folder.gltf" -o "$work/e5.png"
expect_error 2 "/dev/null: is a character device, not a regular file" -- render /dev/null -o "$work/e5.png"
expect_error 2 "$work/odd/fifo.gltf: is a FIFO, not a regular file" -- compare "$work/odd/fifo.gltf"
expect_error 2 "$work/odd/fifo.png: is a FIFO, not a regular file" -- diff "$work/d1.png" "$work/odd/fifo.png"
expect_error 2 "$work/odd/fifo.png: is a FIFO, not a regular file" -- diff "$work/odd/fifo.png" "$work/d1.png"
expect_error 2 "/dev/zero: is a character device, not a regular file" -- diff /dev/zero "$work/d1.png"
expect_error 2 "$work/odd: is a folder, not a regular file" -- diff "$work/odd" "$work/d1.png"
# A buffer URI naming a FIFO, from a model that is otherwise fine.
cp "$source_dir/assets/cube.gltf" "$work/odd/cube.gltf"
mkfifo "$work/odd/cube.bin"
expect_error 2 "refuses to read 'cube.bin': it is a FIFO, not a regular file" -- render "$work/odd/cube.gltf" -o "$work/e5.png"
rm "$work/odd/cube.bin"
mkdir "$work/odd/cube.bin"
expect_error 2 "refuses to read 'cube.bin': it is a folder, not a regular file" -- render "$work/odd/cube.gltf" -o "$work/e5.png"
mkdir -p "$work/odd/shaders"
cp "$source_dir"/shaders/* "$work/odd/shaders/"
rm "$work/odd/shaders/lighting.glsl"
mkfifo "$work/odd/shaders/lighting.glsl"
expect_error 2 "$work/odd/shaders/lighting.glsl: shader file: is a FIFO, not a regular file" -- render -o "$work/e5.png" --shaders "$work/odd/shaders"
expect_error 2 "--from $work/odd/fifo.png: is a FIFO, not a regular file" -- bench --from "$work/odd/fifo.png"
[ -e "$work/e5.png" ] && fail "a PNG was written for a path that is not a file" || pass

# --- bytes from a file reach the terminal escaped; a library's own lines do not reach it --------
sed 's|"uri" *: *"cube.bin"|"uri": "cube\\u001b[31m\\nred.bin"|' "$source_dir/assets/cube.gltf" >"$work/odd/ansi.gltf"
expect_error 2 "buffer 'cube\\x1b[31m\\x0ared.bin' does not exist" -- render "$work/odd/ansi.gltf" -o "$work/e6.png"
grep -q $'\x1b' "$work/err" && fail "an escape sequence from the file reached the terminal" || pass
# A texture whose PNG is broken: shadelab's one line, not libpng's "libpng error" before it.
printf '\x89PNG\r\n\x1a\n\0\0\0\x0dIHDRbroken-header-crc' >"$work/odd/broken.png"
sed 's|"uri" *: *"plane-checker.png"|"uri": "broken.png"|' "$source_dir/assets/plane.gltf" >"$work/odd/plane.gltf"
cp "$source_dir/assets/plane.bin" "$work/odd/plane.bin"
expect_error 2 "image 0: cannot decode png" -- render "$work/odd/plane.gltf" -o "$work/e6.png"

# --- writes that fail: the old file stays byte-identical, nothing says "wrote" -----------------
# expect_kept WHAT FILE...: every FILE is as saved by `keep`, and no temporary is left beside it.
keep() { for f in "$@"; do cp -p "$f" "$f.saved"; done; }
expect_kept() {
    local what=$1 f ok=1
    shift
    for f in "$@"; do
        cmp -s "$f" "$f.saved" || { fail "$what: $f was changed"; ok=0; }
        compgen -G "$(dirname "$f")/.$(basename "$f").*.tmp" >/dev/null && { fail "$what: a temporary of $f is left"; ok=0; }
    done
    grep -q "^wrote" "$work/out" && { fail "$what: said it wrote: $(cat "$work/out")"; ok=0; }
    [ "$ok" -eq 1 ] && pass
}
# prlimit_error CODE TEXT -- ARGS: expect_error under a 4 KiB file-size limit (no root needed).
prlimit_error() {
    runner=(prlimit --fsize=4096)
    expect_error "$@"
    runner=()
}
mkdir -p "$work/w"
"$shadelab" render -o "$work/w/keep.png" --size 32x24 >/dev/null 2>&1
"$shadelab" render --mode all -o "$work/w/set.png" --size 32x24 >/dev/null 2>&1
keep "$work/w/keep.png" "$work/w/set-flat.png" "$work/w/set-gouraud.png" "$work/w/set-phong.png"
prlimit_error 2 "$work/w/keep.png: cannot write: File too large" -- render -o "$work/w/keep.png" --size 256x192
expect_kept "render under a file-size limit" "$work/w/keep.png"
prlimit_error 2 "cannot write: File too large" -- render --mode all -o "$work/w/set.png" --size 256x192
expect_kept "render --mode all under a file-size limit" "$work/w/set-flat.png" "$work/w/set-gouraud.png" "$work/w/set-phong.png"
# --mode all whose third file cannot be written: the first two are not replaced either.
mv "$work/w/set-phong.png" "$work/w/phong.saved"
mkdir "$work/w/set-phong.png"
expect_error 2 "$work/w/set-phong.png: cannot write: it is a folder" -- render --mode all -o "$work/w/set.png" --size 64x48
expect_kept "render --mode all with the third file failing" "$work/w/set-flat.png" "$work/w/set-gouraud.png"
rmdir "$work/w/set-phong.png" && mv "$work/w/phong.saved" "$work/w/set-phong.png"
# The other writers: diff's heat map, compare's --save and --heatmap, bench's charts.
"$shadelab" render -o "$work/w/d1.png" --size 256x192 >/dev/null 2>&1
"$shadelab" render -o "$work/w/d2.png" --size 256x192 --light -3,3,1 >/dev/null 2>&1
"$shadelab" diff "$work/w/d1.png" "$work/w/d2.png" --heatmap "$work/w/heat.png" >/dev/null 2>&1
"$shadelab" compare --size 64x48 --save "$work/w/save.png" --heatmap "$work/w/cmp.png" >/dev/null 2>&1
keep "$work/w/heat.png" "$work/w/save-phong-egl.png" "$work/w/save-phong-cpu.png" "$work/w/cmp.png"
prlimit_error 2 "$work/w/heat.png: cannot write: File too large" -- diff "$work/w/d1.png" "$work/w/d2.png" --heatmap "$work/w/heat.png" --fail 1
expect_kept "diff --heatmap under a file-size limit" "$work/w/heat.png"
prlimit_error 2 "cannot write: File too large" -- compare --size 256x192 --save "$work/w/save.png" --heatmap "$work/w/cmp.png"
expect_kept "compare --save --heatmap under a file-size limit" "$work/w/save-phong-egl.png" "$work/w/save-phong-cpu.png" "$work/w/cmp.png"
if "$shadelab" bench --from "$source_dir/docs/trade/bench.json" --out "$work/w/charts" >/dev/null 2>&1; then
    charts=("$work"/w/charts/*.png)
    keep "${charts[@]}"
    prlimit_error 2 "cannot write: File too large" -- bench --from "$source_dir/docs/trade/bench.json" --out "$work/w/charts"
    expect_kept "bench --from under a file-size limit" "${charts[@]}"
else
    fail "bench --from docs/trade/bench.json did not draw its charts"
fi
# A legal 250-byte name: its temporary must fit NAME_MAX too.
long="$work/w/$(printf 'n%.0s' $(seq 246)).png"
"$shadelab" render -o "$long" --size 32x24 >"$work/out" 2>"$work/err" && is_png "$long" && pass \
    || fail "a 250-byte output name: $(cat "$work/err")"
# A full disk: a tiny tmpfs (needs root, as CI has; skipped where mounting is not allowed).
mkdir -p "$work/full"
if mount -t tmpfs -o size=256k tmpfs "$work/full" 2>/dev/null; then
    "$shadelab" render -o "$work/full/keep.png" --size 32x24 >/dev/null 2>&1
    keep "$work/full/keep.png"
    mv "$work/full/keep.png.saved" "$work/w/full-keep.saved"
    dd if=/dev/zero of="$work/full/filler" bs=4k >/dev/null 2>&1 || true # until the disk is full
    truncate -s -8k "$work/full/filler" # room for a part of the new PNG, not all of it
    expect_error 2 "$work/full/keep.png: cannot write: No space left on device" -- render -o "$work/full/keep.png" --size 400x300
    cmp -s "$work/full/keep.png" "$work/w/full-keep.saved" && pass || fail "full disk: keep.png was changed"
    [ "$(ls -A "$work/full")" = "$(printf 'filler\nkeep.png')" ] && pass || fail "full disk: left $(ls -A "$work/full")"
    umount "$work/full"
else
    echo "SKIP: the full-disk case (mount -t tmpfs is not allowed here)"
fi

# --- start-up: a command loads only the libraries it uses (docs/DESIGN.md, "Start-up") ---------
# The shared objects a run maps, by file name, as the dynamic linker reports them.
loaded_by() { LD_DEBUG=files "$shadelab" "$@" 2>&1 >/dev/null | sed -n 's/.*file=\([^ ;]*\).*/\1/p' | xargs -r -n1 basename | sort -u; }
heavy='libOpenImageIO|libOSMesa|libglfw|libX11\.so|libcairo|libshadelab-cairo|libtomlplusplus'
needed=$(readelf -d "$shadelab" | grep NEEDED)
echo "$needed" | grep -Eq "$heavy|libLLVM" && fail "the binary links what only some commands use: $needed" || pass
for args in "--help" "--version" "help render" "view --help"; do
    loaded=$(loaded_by $args)
    echo "$loaded" | grep -Eq "$heavy|libLLVM" && fail "shadelab $args loads $(echo "$loaded" | grep -E "$heavy|libLLVM" | tr '\n' ' ')" || pass
done
loaded=$(loaded_by render -o "$work/startup.png" --size 32x24)
echo "$loaded" | grep -q '^libEGL_mesa' && pass || fail "render did not load Mesa's EGL: $loaded" # the probe sees loads
echo "$loaded" | grep -Eq "$heavy" && fail "render of the built-in sphere loads $(echo "$loaded" | grep -E "$heavy" | tr '\n' ' ')" || pass
loaded=$(loaded_by render "$box" -o "$work/startup.png" --size 32x24) # textures: the image module
echo "$loaded" | grep -q '^libshadelab-oiio\.so$' && echo "$loaded" | grep -q '^libOpenImageIO' && pass \
    || fail "render of a textured model did not load the image module"
loaded=$(loaded_by compare --size 32x24)
echo "$loaded" | grep -q '^libOpenImageIO' && pass || fail "compare did not load OpenImageIO"
# The chart module is for bench's charts (and info's versions), not compare (OpenImageIO itself
# brings libcairo to compare).
echo "$loaded" | grep -q '^libshadelab-cairo' && fail "compare loads the chart module" || pass
if [[ $backends == *osmesa* ]]; then
    loaded=$(loaded_by render --backend osmesa -o "$work/startup.png" --size 32x24)
    echo "$loaded" | grep -q '^libOSMesa' && ! echo "$loaded" | grep -Eq 'libOpenImageIO|libglfw' && pass \
        || fail "render --backend osmesa loads: $(echo "$loaded" | grep -E "$heavy" | tr '\n' ' ')"
fi

verdict cli
