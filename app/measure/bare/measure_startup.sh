#!/usr/bin/env bash
# measure_startup.sh BUILD_DIR [RUNS]: how long `shadelab render` takes as a whole process,
# against shadelab-bare, a program of the project's own that does the same GL work with nothing
# but libEGL, libGLESv2 and libpng (bare_render.cpp), so the ratio is shadelab's own start-up
# and overhead.
#
#   BUILD_DIR  holds shadelab, shadelab-bare and shadelab-bare-inputs (build/, after
#              `cmake --build build --target shadelab shadelab-bare shadelab-bare-inputs`)
#   RUNS       timed runs of each program per row (default 7)
#
# For 800x600 and 1920x1080 it writes shadelab-bare's inputs once (shadelab-bare-inputs: the
# shaders, buffers, uniforms and state shadelab sends to GL for the built-in scene at that
# size), then checks, untimed, that `shadelab render` and shadelab-bare write the same PNG,
# byte for byte (same pixels, same libpng settings), and the same pixels by
# `shadelab diff --fail 0`, and that the check can fail (shadelab's flat image must differ):
# equal images are the proof that both programs did the same work. Then one untimed warm-up of
# each (Mesa's shader cache and the page cache are warm for both alike), then RUNS rounds that
# alternate the two, each timed as a whole process on the wall clock (bash's EPOCHREALTIME).
# `shadelab --help` and `shadelab --version` are timed the same way, alternately.
#
# It prints a markdown table of the medians (and, for the renders, shadelab / bare) on stdout;
# exit status 1, with the reason on stderr, when a program fails or the images differ.
set -euo pipefail
export LC_ALL=C # EPOCHREALTIME with a '.'

usage() { echo "usage: $0 BUILD_DIR [RUNS]" >&2; exit 2; }
[ $# -ge 1 ] && [ $# -le 2 ] || usage
build=$1
runs=${2:-7}
[[ $runs =~ ^[1-9][0-9]*$ ]] || { echo "$0: RUNS '$runs': expected a positive integer" >&2; exit 2; }
shadelab=$build/shadelab
bare=$build/shadelab-bare
inputs=$build/shadelab-bare-inputs
for program in "$shadelab" "$bare" "$inputs"; do
    [ -x "$program" ] || { echo "$0: $program: not built (build the targets shadelab shadelab-bare shadelab-bare-inputs)" >&2; exit 1; }
done

tmp=$(mktemp -d "${TMPDIR:-/tmp}/shadelab-startup.XXXXXX")
trap 'rm -rf "$tmp"' EXIT

die() { echo "$0: $*" >&2; exit 1; }

# micros NAME COMMAND...: runs COMMAND (output discarded), appends its wall time in
# microseconds to the array NAME; a failing command stops the measurement.
micros() {
    local -n into=$1
    shift
    local start=$EPOCHREALTIME
    "$@" >/dev/null 2>"$tmp/stderr" || die "$* failed: $(head -c 500 "$tmp/stderr")"
    local end=$EPOCHREALTIME
    into+=($((${end/./} - ${start/./})))
}

# median VALUES...: the middle value (the mean of the two middle ones for an even count), in s.
median() {
    printf '%s\n' "$@" | sort -n | awk '{ v[NR] = $1 } END {
        m = (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2; printf "%.3f", m / 1e6 }'
}

rows=()
for size in 800x600 1920x1080; do
    width=${size%x*}
    height=${size#*x}
    dir=$tmp/inputs-$size
    "$inputs" "$dir" "$width" "$height" || die "shadelab-bare-inputs failed for $size"

    # Untimed: the same pixels, and a check that can tell.
    "$shadelab" render --size "$size" -o "$tmp/A.png" >/dev/null || die "shadelab render failed at $size"
    "$bare" "$dir" "$width" "$height" "$tmp/B.png" || die "shadelab-bare failed at $size"
    cmp -s "$tmp/A.png" "$tmp/B.png" || die "$size: shadelab render and shadelab-bare wrote different PNG files"
    "$shadelab" diff "$tmp/A.png" "$tmp/B.png" --fail 0 >"$tmp/diff.txt" 2>&1 ||
        die "$size: shadelab render and shadelab-bare wrote different pixels, so they did not do the same work:
$(cat "$tmp/diff.txt")"
    "$shadelab" render --size "$size" --mode flat -o "$tmp/F.png" >/dev/null || die "shadelab render --mode flat failed at $size"
    if "$shadelab" diff "$tmp/F.png" "$tmp/B.png" --fail 0 >/dev/null 2>&1; then
        die "$size: the flat image equals shadelab-bare's Phong image: the pixel check proves nothing"
    fi

    shadelab_times=()
    bare_times=()
    warm=()
    micros warm "$shadelab" render --size "$size" -o "$tmp/A.png"
    micros warm "$bare" "$dir" "$width" "$height" "$tmp/B.png"
    for ((i = 0; i < runs; i++)); do
        micros shadelab_times "$shadelab" render --size "$size" -o "$tmp/A.png"
        micros bare_times "$bare" "$dir" "$width" "$height" "$tmp/B.png"
    done
    s=$(median "${shadelab_times[@]}")
    b=$(median "${bare_times[@]}")
    rows+=("| render $size (default scene, egl) | $s | $b | $(awk -v s="$s" -v b="$b" 'BEGIN { printf "%.2fx", s / b }') |")
done

help_times=()
version_times=()
warm=()
micros warm "$shadelab" --help
micros warm "$shadelab" --version
for ((i = 0; i < runs; i++)); do
    micros help_times "$shadelab" --help
    micros version_times "$shadelab" --version
done

echo "Wall clock of the whole process, median of $runs alternated runs after one warm-up each; the PNGs checked byte-identical."
echo
echo "| what | shadelab median (s) | bare median (s) | shadelab / bare |"
echo "| --- | ---: | ---: | ---: |"
printf '%s\n' "${rows[@]}"
echo "| shadelab --help | $(median "${help_times[@]}") | | |"
echo "| shadelab --version | $(median "${version_times[@]}") | | |"
