#!/usr/bin/env bash
# `shadelab bench` and `render --backend exact` from the command line: bad options get one
# line naming the option and exit 2 before anything runs; exact renders procedural scenes and
# refuses files without an analytic surface.
# Usage: bench_cli_test.sh SHADELAB SOURCE_DIR
set -uo pipefail
shadelab=$1
source_dir=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# shellcheck source-path=SCRIPTDIR source=../support/harness.sh
source "$(dirname "${BASH_SOURCE[0]}")/../support/harness.sh"

# expect_error "WHAT THE LINE MUST SAY" ARGS...: exit 2, one line on stderr containing it.
expect_error() {
    local needle=$1
    shift
    "$shadelab" "$@" >"$work/out" 2>"$work/err"
    local code=$?
    local lines
    lines=$(wc -l <"$work/err")
    if [[ $code -ne 2 ]]; then fail "$* -> exit $code, expected 2"; return; fi
    if [[ $lines -ne 1 ]]; then fail "$* -> $lines lines on stderr: $(cat "$work/err")"; return; fi
    grep -qF -- "$needle" "$work/err" || fail "$* -> '$(cat "$work/err")' does not say '$needle'"
}

expect_error "--scenes" bench --quick --scenes cylinder --out "$work/a"
expect_error "--modes" bench --quick --modes toon --out "$work/a"
expect_error "--backends" bench --quick --backends vulkan --out "$work/a"
expect_error "--precisions" bench --quick --precisions lowp --out "$work/a"
expect_error "--sizes" bench --quick --sizes 320 --out "$work/a"
expect_error "--sizes" bench --quick --sizes 0x240 --out "$work/a"
expect_error "--tessellations" bench --quick --tessellations 8,x --out "$work/a"
expect_error "--tessellations" bench --quick --scenes sphere --tessellations 2 --out "$work/a"
expect_error "--frames" bench --quick --frames 0 --out "$work/a"
expect_error "--lights" bench --quick --lights 0 --out "$work/a"
expect_error "--lights" bench --quick --lights 1,17 --out "$work/a"
expect_error "--lights" bench --quick --lights , --out "$work/a"
expect_error "--samples" bench --quick --samples 65 --out "$work/a"
expect_error "--markdown" bench --quick --markdown "$work/report.txt" --out "$work/a"
touch "$work/file"
expect_error "--out" bench --quick --out "$work/file"
[[ -e "$work/a" ]] && fail "a refused bench created its --out folder"

# exact: procedural scenes render, with any sample count; files and the cube are refused.
"$shadelab" render --procedural sphere:16 --backend exact --samples 2 --size 64x48 -o "$work/exact.png" \
    >/dev/null 2>"$work/err" || fail "render --backend exact: $(cat "$work/err")"
[[ -s "$work/exact.png" ]] || fail "render --backend exact wrote no PNG"
expect_error "analytic" render "$source_dir/assets/sphere.gltf" --backend exact -o "$work/x.png"
expect_error "analytic" render --procedural cube --backend exact -o "$work/x.png"
expect_error "--samples" render --procedural sphere:16 --backend exact --samples 0 -o "$work/x.png"
expect_error "--procedural" render --procedural sphere:2 -o "$work/x.png"
expect_error "--procedural" render --procedural cone:8 -o "$work/x.png"
expect_error "--procedural" render "$source_dir/assets/sphere.gltf" --procedural sphere:16 -o "$work/x.png"
[[ -e "$work/x.png" ]] && fail "a refused render wrote its output"

# --lights: every listed count is a cell of its own, with its own exact image.
"$shadelab" bench --scenes sphere --lights 3,1 --modes phong --backends cpu --precisions highp --sizes 64x48 \
    --tessellations 8 --repeats 1 --no-progress --out "$work/lights" >/dev/null 2>"$work/err" ||
    fail "bench --lights 3,1: $(cat "$work/err")"
lights_column=$(head -1 "$work/lights/bench.csv" | tr ',' '\n' | grep -nx lights | cut -d: -f1)
if [[ -z "$lights_column" ]]; then
    fail "bench.csv has no lights column"
else
    counts=$(tail -n +2 "$work/lights/bench.csv" | cut -d, -f"$lights_column" | sort -n | tr '\n' ' ')
    [[ "$counts" == "1 3 " ]] || fail "bench --lights 3,1: light counts '$counts', expected '1 3 '"
fi
[[ -s "$work/lights/exact/sphere-64x48.png" && -s "$work/lights/exact/sphere-64x48-3lights.png" ]] ||
    fail "bench --lights 3,1 did not write an exact image per light count: $(ls "$work/lights/exact")"

# --from: the charts and the report again from bench.json, the same bytes as the run's.
run_dir="$work/from"
"$shadelab" bench --scenes sphere,lights --lights 1,2 --tessellations 8,16 --modes gouraud,phong \
    --backends cpu --precisions highp --sizes 64x48 --repeats 1 --no-progress --out "$run_dir" \
    --markdown "$run_dir/report.md" >/dev/null 2>"$work/err" || fail "bench for --from: $(cat "$work/err")"
mkdir -p "$work/first"
cp "$run_dir"/*.png "$run_dir"/*.svg "$run_dir/report.md" "$work/first/"
rm "$run_dir"/pareto.png "$run_dir"/lights.png "$run_dir"/pareto.svg "$run_dir"/lights.svg "$run_dir/report.md"
"$shadelab" bench --from "$run_dir/bench.json" --markdown "$run_dir/report.md" >/dev/null 2>"$work/err" ||
    fail "bench --from: $(cat "$work/err")"
for file in pareto.png lights.png pareto.svg lights.svg report.md; do
    cmp -s "$work/first/$file" "$run_dir/$file" || fail "bench --from: $file differs from the run's"
done
cmp -s "$work/first/contact-sheet.png" "$run_dir/contact-sheet.png" ||
    fail "bench --from touched the contact sheet it cannot redraw"
# Negative control: the same paths, a doctored rmse: the report and the chart change.
sed 's/"rmse": [0-9.e+-]*/"rmse": 0.5/' "$run_dir/bench.json" >"$work/doctored.json"
"$shadelab" bench --from "$work/doctored.json" --out "$run_dir" --markdown "$run_dir/report.md" \
    >/dev/null 2>&1 || fail "bench --from a doctored file failed"
cmp -s "$work/first/report.md" "$run_dir/report.md" && fail "bench --from: a doctored rmse left the report unchanged"
cmp -s "$work/first/pareto.png" "$run_dir/pareto.png" && fail "bench --from: a doctored rmse left pareto.png unchanged"
echo '{"config": ' >"$work/truncated.json"
expect_error "--from" bench --from "$work/truncated.json"
expect_error "--from $work/missing.json: no such file" bench --from "$work/missing.json"
sed 's/"footprint_pixels"/"footprint"/' "$run_dir/bench.json" >"$work/renamed.json"
expect_error "footprint_pixels" bench --from "$work/renamed.json" --out "$work/renamed"
expect_error "--scenes" bench --from "$run_dir/bench.json" --scenes sphere
# --chart-format: SVG only writes no PNG chart and links the SVGs; a wrong name is refused.
"$shadelab" bench --from "$run_dir/bench.json" --out "$work/svg-only" --chart-format svg --markdown "$work/svg-only/r.md" \
    >/dev/null 2>&1 || fail "bench --from --chart-format svg failed"
[[ -s "$work/svg-only/pareto.svg" && ! -e "$work/svg-only/pareto.png" ]] || fail "--chart-format svg: $(ls "$work/svg-only")"
grep -q '](./pareto.svg)' "$work/svg-only/r.md" || fail "--chart-format svg: the report does not link pareto.svg"
head -c 300 "$work/svg-only/pareto.svg" | grep -q 'width="1200px" height="800px"' || fail "pareto.svg is not 1200x800 pixels"
expect_error "--chart-format: 'pgn' is not one of png or svg; did you mean 'png'?" bench --from "$run_dir/bench.json" --chart-format pgn
[[ -e "$work/renamed" ]] && fail "a refused bench --from created its --out folder"

# compare against exact: a fine Phong sphere is closer to it than a coarse one.
fine=$("$shadelab" compare --procedural sphere:128 --against exact --size 160x120 --json 2>/dev/null)
coarse=$("$shadelab" compare --procedural sphere:8 --against exact --size 160x120 --json 2>/dev/null)
rmse() { sed -n 's/.*"rmse": *\([0-9.e+-]*\).*/\1/p' | head -1; }
fine_rmse=$(echo "$fine" | rmse)
coarse_rmse=$(echo "$coarse" | rmse)
if [[ -z "$fine_rmse" || -z "$coarse_rmse" ]]; then
    fail "compare --against exact --json gave no rmse: $fine"
elif ! awk -v f="$fine_rmse" -v c="$coarse_rmse" 'BEGIN { exit !(f < c) }'; then
    fail "compare --against exact: sphere:128 rmse $fine_rmse is not below sphere:8's $coarse_rmse"
fi

if [[ $failures -ne 0 ]]; then echo "$failures check(s) failed"; exit 1; fi
echo "all bench/exact command-line checks passed"
