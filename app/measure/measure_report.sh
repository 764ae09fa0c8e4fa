#!/usr/bin/env bash
# Issue 42's goals for what CI systems read, measured (not a test):
# 1. the shipped suite's run time, against what its JUnit XML and report.html cost: `suite
#    junit` and `suite report` on the run's results.csv, each a whole process (its start and
#    the CSV read included: more than the run spends writing them itself); medians of RUNS;
# 2. a run of 1,008 cases, held to zero thresholds so that many fail with their three
#    pictures: report.html's size, the pictures' size beside it, and how long headless chromium
#    takes from the navigation to the load event (tests/suite/report_browser.py), median of RUNS.
# Usage: measure_report.sh BUILD_DIR SOURCE_DIR [RUNS]
set -u
shadelab=$1/shadelab
source_dir=$(cd "$2" && pwd)
runs=${3:-5}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
median() { sort -g | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }
seconds() { # COMMAND...: its wall time in seconds
    local start end
    start=$(date +%s.%N)
    "$@" >/dev/null 2>&1
    end=$(date +%s.%N)
    awk -v a="$start" -v b="$end" 'BEGIN { printf "%.4f\n", b - a }'
}

for i in $(seq 1 "$runs"); do
    rm -rf "$work/shipped"
    "$shadelab" suite run "$source_dir/tests/suite/shipped.toml" --out "$work/shipped" -j 2 \
        | sed -n 's/.* in \([0-9.]*\) s (.*/\1/p' >>"$work/run.txt"
    seconds "$shadelab" suite junit "$work/shipped/results.csv" -o "$work/j.xml" >>"$work/junit.txt"
    seconds "$shadelab" suite report "$work/shipped/results.csv" -o "$work/r.html" >>"$work/html.txt"
done
run=$(median <"$work/run.txt") junit=$(median <"$work/junit.txt") html=$(median <"$work/html.txt")
echo "shipped suite ($(($(wc -l <"$work/shipped/results.csv") - 1)) cases, -j 2), medians of $runs:" \
    "run $run s; suite junit $junit s; suite report $html s;" \
    "both $(awk -v r="$run" -v j="$junit" -v h="$html" 'BEGIN { printf "%.1f", 100 * (j + h) / r }')% of the run"

cat >"$work/large.toml" <<TOML
name = "large"
[defaults]
modes = ["flat", "gouraud", "phong"]
sizes = ["96x72", "128x96", "160x120"]
cameras = ["default", "side"]
precisions = ["highp", "mediump"]
interpolations = ["perspective", "screen"]
thresholds = { fail = 0, failpercent = 0 }
[cameras.side]
view_direction = [1.0, -0.3, 0.25]
[[models]]
path = "$source_dir/assets/*.gltf"
[[models]]
procedural = "sphere:8"
[[models]]
procedural = "sphere:16"
[[models]]
procedural = "sphere:24"
[[models]]
procedural = "torus:8"
[[models]]
procedural = "torus:24"
[[models]]
procedural = "torus:16"
[[models]]
procedural = "teapot:4"
[[models]]
procedural = "plane:4"
[[models]]
procedural = "cube"
TOML
"$shadelab" suite run "$work/large.toml" --out "$work/large" -j 2 2>/dev/null | tail -1
cases=$(($(wc -l <"$work/large/results.csv") - 1))
pictures=$(du -sb "$work/large/actual" "$work/large/expected" "$work/large/heatmaps" 2>/dev/null \
    | awk '{ s += $1 } END { print s + 0 }')
for i in $(seq 1 "$runs"); do
    /usr/bin/python3 "$source_dir/tests/suite/report_browser.py" large "$work/large/report.html" \
        "$work/large/results.csv" | sed -n 's/^opened .* in \([0-9.]*\) s$/\1/p' >>"$work/open.txt"
done
echo "a $cases-case run: report.html $(stat -c %s "$work/large/report.html") bytes, its pictures" \
    "beside it $pictures bytes; opened in chromium (navigation to load event), median of $runs:" \
    "$(median <"$work/open.txt") s"
