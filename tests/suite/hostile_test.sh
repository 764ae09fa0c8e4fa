#!/usr/bin/env bash
# Files from strangers in CI (docs/hostile.md, "Folders and files from CI"): the shard folders
# `suite merge` and `bench --merge` read, the run folder `--resume` continues, the --out folder a
# job may have prepared, baselines, skips and flakes anyone may edit, suites and bench.json
# files. Each is built here as a hostile contributor would write it: symbolic links to a folder
# outside, names with "..", a dangling link in --out, expressions that backtrack or nest
# 20,000 deep, a large blank baseline, counts in the billions, a file name holding a line break
# and shell words. Every refusal is one line with exit 2 and nothing written; nothing outside
# this test's own folder changes (checksums before and after); the peak memory of the largest
# inputs is held to a bound; every command runs under a watchdog (a hang fails).
# Usage: hostile_test.sh SHADELAB PEAK_RSS [--report]
# --report prints the measured cases' peaks and times as a Markdown table (docs/hostile.md).
set -u
shadelab=$1
peak_rss=$2
report=${3:-}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# pass, fail, sl, expect_rc, expect_error, csvq, rows, write_small
# shellcheck source=lib.sh
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

# --- what no command may read into its result, or write ----------------------------------------
outside=$work/outside
secret="secret-$$-not-for-any-artifact"
mkdir -p "$outside/heat/sphere/phong/egl/64x48" "$outside/logs"
printf '%s\n' "$secret" >"$outside/passwd"
printf '%s\n' "$secret" >"$outside/heat/sphere/phong/egl/64x48/default.png"
printf '%s\n' "$secret" >"$outside/target"
snapshot() { (cd "$outside" && find . -printf '%y %p %l\n' | sort && find . -type f -exec sha256sum {} + | sort); }
before=$(snapshot)
# untouched NAME DIR...: nothing outside changed, and no DIR holds a byte of what is there.
untouched() {
    local name=$1
    shift
    [ "$(snapshot)" = "$before" ] && pass || fail "$name: something outside the folders named changed: $(diff <(echo "$before") <(snapshot) | head -5)"
    local dir
    for dir in "$@"; do
        if [ -e "$dir" ] && grep -rqsF -- "$secret" "$dir"; then fail "$name: $dir holds a file from outside"; else pass; fi
    done
}
# absent NAME PATH: a refusal wrote nothing there.
absent() { [ ! -e "$2" ] && pass || fail "$1: $2 was written though the command refused"; }

# measure NAME INPUT_BYTES BOUND_MIB ARGS...: shadelab ARGS under the watchdog and the meter; like
# sl, with the meter's line taken off stderr, and a FAIL when the peak passes BOUND_MIB.
measured=""
measure() {
    local name=$1 input=$2 bound=$3
    shift 3
    timeout -k 5 60 "$peak_rss" "$shadelab" "$@" >"$work/$name.out" 2>"$work/$name.raw"
    rc=$?
    if [ "$rc" -eq 124 ] || [ "$rc" -eq 137 ]; then fail "$name: shadelab $*: hung (killed after 60 s)"; fi
    grep -v '^peak_rss_kib=' "$work/$name.raw" >"$work/$name.err"
    local kib
    kib=$(sed -n 's/^peak_rss_kib=\([0-9]*\) .*/\1/p' "$work/$name.raw")
    if [ -z "$kib" ]; then fail "$name: no measurement"; return; fi
    if [ "$kib" -le $((bound * 1024)) ]; then pass; else fail "$name: peak $((kib / 1024)) MiB, over the bound of $bound MiB"; fi
    local ms
    ms=$(sed -n 's/^peak_rss_kib=[0-9]* wall_ms=\([0-9]*\)$/\1/p' "$work/$name.raw")
    measured+=$(printf '| %s | %s | %s | %d MiB | %d MiB | %s s |' "$name" "$([ "$rc" -eq 2 ] && echo refused || echo "exit $rc")" \
        "$input" $((kib / 1024)) "$bound" "$(awk -v m="$ms" 'BEGIN {printf "%.2f", m / 1000}')")$'\n'
}

# --- 1. suite merge: shards whose files lead outside -----------------------------------------------
write_small "$work/strict.toml" 'thresholds = { fail = 0, failpercent = 0, hardfail = 0 }'
stepped=sphere/phong/egl/64x48/default # the one failing case (lib.sh)
sl s1 -- suite run "$work/strict.toml" --out "$work/s1" --shard 1/2 -j 2
sl s2 -- suite run "$work/strict.toml" --out "$work/s2" --shard 2/2 -j 2
if grep -q "^$stepped," "$work/s1/results.csv"; then bad=s1 good=s2; else bad=s2 good=s1; fi
[ -f "$work/$bad/heatmaps/$stepped.png" ] && pass || fail "the failing shard $bad kept no heat map"
sl merged -- suite merge "$work/s1" "$work/s2" --out "$work/m0"
expect_rc merged 1 # the control: the shards as written merge, their failure's heat map copied
[ -f "$work/m0/heatmaps/$stepped.png" ] && pass || fail "merged: the heat map was not copied"
[ -f "$work/m0/actual/$stepped.png" ] && [ -f "$work/m0/expected/$stepped.png" ] && pass \
    || fail "merged: the two images compared were not copied with their heat map"

# shard NAME: a copy of the failing shard to tamper with, in $work/NAME
shard() { rm -rf "${work:?}/$1"; cp -r "$work/$bad" "$work/$1"; }
shard link-heatmaps
rm -rf "$work/link-heatmaps/heatmaps"
ln -s "$outside/heat" "$work/link-heatmaps/heatmaps"
sl link-heatmaps -- suite merge "$work/link-heatmaps" "$work/$good" --out "$work/m1"
expect_error link-heatmaps "heatmaps is a symbolic link" "follows no link inside"
absent link-heatmaps "$work/m1"
untouched link-heatmaps "$work/m1"

# The images beside a heat map, found by its name: a link in their place is refused alike.
shard link-actual
rm -f "$work/link-actual/actual/$stepped.png"
ln -s "$outside/passwd" "$work/link-actual/actual/$stepped.png"
sl link-actual -- suite merge "$work/link-actual" "$work/$good" --out "$work/m1a"
expect_error link-actual "default.png is a symbolic link"
absent link-actual "$work/m1a"

shard named-passwd
sed -i "s#heatmaps/$stepped.png#heatmaps/../../outside/passwd#" "$work/named-passwd/results.csv"
sl named-passwd -- suite merge "$work/named-passwd" "$work/$good" --out "$work/m2"
expect_error named-passwd "names 'heatmaps/../../outside/passwd' where its run writes heatmaps/$stepped.png"
absent named-passwd "$work/m2"

shard named-log # a crashed case's log is named in its detail
python3 - "$work/named-log/results.csv" "$stepped" <<'EOF'
import csv, sys
rows = list(csv.reader(open(sys.argv[1], newline="")))
for r in rows[1:]:
    if r[0] == sys.argv[2]:
        r[14] += " (log: logs/../../../outside/passwd)"
csv.writer(open(sys.argv[1], "w", newline=""), lineterminator="\n").writerows(rows)
EOF
sl named-log -- suite merge "$work/named-log" "$work/$good" --out "$work/m3"
expect_error named-log "where its run writes logs/$stepped.log"
absent named-log "$work/m3"

shard link-results
mv "$work/link-results/results.csv" "$outside/results.csv"
ln -s "$outside/results.csv" "$work/link-results/results.csv"
before=$(snapshot)
sl link-results -- suite merge "$work/link-results" "$work/$good" --out "$work/m4"
expect_error link-results "results.csv is a symbolic link"
absent link-results "$work/m4"

# run_json NAME PYTHON: a copy of the failing shard whose run.json (j) PYTHON edits
run_json() {
    shard "$1"
    python3 -c "import json, sys; j = json.load(open(sys.argv[1])); $2; json.dump(j, open(sys.argv[1], 'w'))" \
        "$work/$1/run.json"
}
run_json dotdot-name 'j["names"][0] = "../../outside/passwd"'
sl dotdot-name -- suite merge "$work/dotdot-name" "$work/$good" --out "$work/m5"
expect_error dotdot-name "names[0]: '../../outside/passwd' is not a case name"
run_json huge-shard 'j["shard"] = "1/2000000000"'
sl huge-shard -- suite merge "$work/huge-shard" --out "$work/m6"
expect_error huge-shard "\"shard\" '1/2000000000': expected K/N"
run_json many-shards 'j["shard"] = "1/100000"'
sl many-shards -- suite merge "$work/many-shards" --out "$work/m7"
expect_error many-shards "shards 2/100000, 3/100000" "and 99989 more are missing"
run_json negative-count 'j["cases"] = -1'
sl negative-count -- suite merge "$work/negative-count" --out "$work/m8"
expect_error negative-count "run.json: \"cases\": -1 is not a whole number from 0 to 1000000"
run_json string-count 'j["cases"] = "9"'
sl string-count -- suite merge "$work/string-count" --out "$work/m8"
expect_error string-count "\"cases\": is a string, not a whole number"
shard overflow
printf '{"cases": 1e999}' >"$work/overflow/run.json"
sl overflow -- suite merge "$work/overflow" --out "$work/m12"
expect_error overflow "run.json: not JSON (number overflow parsing '1e999')"
run_json twice 'j["names"][1] = j["names"][0]'
sl twice -- suite merge "$work/twice" "$work/$good" --out "$work/m9"
expect_error twice "run.json: names a case twice"
shard report-type
python3 -c 'import json, sys; j = json.load(open(sys.argv[1])); j["seconds"] = "x"; json.dump(j, open(sys.argv[1], "w"))' \
    "$work/report-type/report.json"
sl report-type -- suite merge "$work/report-type" "$work/$good" --out "$work/m10"
expect_error report-type "report.json: \"seconds\": is a string, not a number"
shard deep
python3 -c 'import sys; open(sys.argv[1], "w").write("[" * 100000 + "]" * 100000)' "$work/deep/run.json"
sl deep -- suite merge "$work/deep" --out "$work/m11"
expect_error deep "run.json: its JSON nests 100000 levels deep"
untouched "suite merge" "$work"/m*

# --- 2. suite run: an --out folder with links in it ------------------------------------------------
mkdir -p "$work/out-links"
ln -s "$outside/target" "$work/out-links/failures.csv"
ln -s "$outside/new-report" "$work/out-links/report.md" # dangling: would be created outside
ln -s "$outside/heat" "$work/out-links/heatmaps"
ln -s "$outside/run" "$work/out-links/run.json"
sl out-links -- suite run "$work/strict.toml" --out "$work/out-links" -j 2
expect_rc out-links 1
untouched out-links "$work/out-links"
[ -f "$work/out-links/failures.csv" ] && [ ! -L "$work/out-links/failures.csv" ] && [ "$(rows "$work/out-links/failures.csv")" -eq 1 ] \
    && pass || fail "out-links: failures.csv is not the run's own file"
[ -d "$work/out-links/heatmaps" ] && [ ! -L "$work/out-links/heatmaps" ] && [ -f "$work/out-links/heatmaps/$stepped.png" ] \
    && pass || fail "out-links: the heat map is not in a folder of the run's own"
mkdir -p "$work/dangling"
ln -s "$outside/created-by-run" "$work/dangling/results.csv"
sl dangling -- suite run "$work/strict.toml" --out "$work/dangling"
expect_error dangling "holds the results of a run"
shard resume-link
mv "$work/resume-link/results.csv" "$outside/resume.csv"
ln -s "$outside/resume.csv" "$work/resume-link/results.csv"
before=$(snapshot)
sl resume-link -- suite run "$work/strict.toml" --out "$work/resume-link" --resume --shard "$(python3 -c \
    'import json, sys; print(json.load(open(sys.argv[1]))["shard"])' "$work/$bad/run.json")"
expect_error resume-link "results.csv is a symbolic link"
untouched "suite run" "$work/dangling" "$work/resume-link"

# --- 3. bench --merge and --exact-dir -------------------------------------------------------------
# shellcheck disable=SC2054 # the commas are shadelab's list separators
TINY=(--scenes sphere --modes phong --tessellations 8,16 --backends cpu --precisions highp --sizes 32x24
      --frames 1 --repeats 1 --samples 1 --no-progress)
sl b1 -- bench "${TINY[@]}" --shard 1/2 --out "$work/b1"
sl b2 -- bench "${TINY[@]}" --shard 2/2 --out "$work/b2"
sl bmerged -- bench --merge "$work/b1" "$work/b2" --out "$work/bm0" --chart-format svg
expect_rc bmerged 0
# bench_json NAME PYTHON: a copy of shard 1 whose bench.json (j) PYTHON edits
bench_json() {
    rm -rf "${work:?}/$1"
    cp -r "$work/b1" "$work/$1"
    python3 -c "import json, sys; j = json.load(open(sys.argv[1])); $2; json.dump(j, open(sys.argv[1], 'w'))" \
        "$work/$1/bench.json"
}
bench_json scene-path 'j["exact_images"][0]["scene"] = "../../../outside/NAME"'
sl scene-path -- bench --merge "$work/scene-path" "$work/b2" --out "$work/bm1"
expect_error scene-path "exact_images[0]: scene '../../../outside/NAME' is not in config.scenes"
absent scene-path "$work/bm1"
bench_json exact-link 'pass'
rm -rf "$work/exact-link/exact"
ln -s "$outside" "$work/exact-link/exact"
cp "$work/b1/exact/sphere-32x24.png" "$outside/sphere-32x24.png"
before=$(snapshot)
sl exact-link -- bench --merge "$work/exact-link" "$work/b2" --out "$work/bm2"
expect_error exact-link "exact is a symbolic link"
bench_json frames 'j["rows"][0]["frames"] = 1000000000'
measure frames "$(stat -c %s "$work/frames/bench.json")" 300 bench --merge "$work/frames" "$work/b2" --out "$work/bm3"
expect_error frames "\"frames\" 1000000000 is more than the config's frames times its repeats"
bench_json exact-many 'j["exact_images"] = j["exact_images"] * 100000'
measure exact-many "$(stat -c %s "$work/exact-many/bench.json")" 600 bench --merge "$work/exact-many" "$work/b2" --out "$work/bm4"
expect_error exact-many "exact_images[1]: the sphere at 32x24 is there twice"
python3 -c 'import json, sys; j = json.load(open(sys.argv[1])); j["rows"] = j["rows"] * 4000; json.dump(j, open(sys.argv[2], "w"))' \
    "$work/bm0/bench.json" "$work/repeated.json"
measure repeated "$(stat -c %s "$work/repeated.json")" 600 bench --from "$work/repeated.json" --out "$work/bm5"
expect_error repeated "rows[2]:" "is there twice"
# A large matrix of real rows (23,040 distinct cells, each a copy of a measured row): --from reads
# and draws it in time and memory linear in the file.
python3 - "$work/bm0/bench.json" "$work/large.json" <<'EOF'
import copy, json, sys
j = json.load(open(sys.argv[1]))
template = j["rows"][0]
ladder = list(range(8, 24))
sizes = [f"{32 + 8 * i}x{24 + 6 * i}" for i in range(40)]
c = j["config"]
c.update(sizes=sizes, modes=["flat", "gouraud", "phong"], backends=["egl", "osmesa", "cpu"], precisions=["highp", "mediump"],
         budgets=[])
c["scenes"] = [{"name": n, "tessellations": ladder, "sizes": sizes, "light_counts": [1]} for n in ("sphere", "torus")]
rows = []
for scene in ("sphere", "torus"):
    for t in ladder:
        for size in sizes:
            w, h = map(int, size.split("x"))
            for backend in ("egl", "osmesa", "cpu"):
                for precision in ("highp", "mediump"):
                    for mode in ("flat", "gouraud", "phong"):
                        r = copy.deepcopy(template)
                        r.update(scene=scene, tessellation=t, width=w, height=h, backend=backend, precision=precision, mode=mode)
                        rows.append(r)
j["rows"], j["exact_images"] = rows, []
j.pop("shards", None)
json.dump(j, open(sys.argv[2], "w"))
EOF
large=$(stat -c %s "$work/large.json")
measure large "$large" $((256 + 8 * large / 1048576)) bench --from "$work/large.json" --out "$work/bm7" --chart-format svg
expect_rc large 0
mkdir -p "$work/bench-out/exact"
ln -s "$outside/target" "$work/bench-out/bench.json"
ln -s "$outside" "$work/bench-out/renders"
ln -s "$outside/heat" "$work/bench-out/exact/sphere-32x24.png"
sl bench-out -- bench --merge "$work/b1" "$work/b2" --out "$work/bench-out" --chart-format svg
expect_rc bench-out 0
[ -f "$work/bench-out/bench.json" ] && [ ! -L "$work/bench-out/bench.json" ] && [ ! -L "$work/bench-out/exact/sphere-32x24.png" ] \
    && pass || fail "bench-out: a link in --out was written through, not replaced"
mkdir -p "$work/exact-dir"
ln -s "$outside/target" "$work/exact-dir/sphere-32x24.exact"
sl exact-dir -- bench "${TINY[@]}" --exact-dir "$work/exact-dir" --out "$work/bm6"
expect_error exact-dir "sphere-32x24.exact is a symbolic link"
untouched "bench" "$work"/bm* "$work/bench-out"

# --- 4. regular expressions that backtrack, nest and go on --------------------------------------
python3 - "$work/patterns.txt" <<'EOF'
import sys
with open(sys.argv[1], "w") as f:
    f.write("(.|.)*Z\n(a*)*b\n(x+x+)+y\n")               # catastrophic for a backtracking engine
    f.write("(" * 20000 + "zq" + ")" * 20000 + "\n")      # recursion per level in std::regex
    f.write("q" * 100000 + "\n")                          # a literal of 100,000 letters
EOF
cp "$work/patterns.txt" "$work/flakes.txt"
printf '^%s$\n' "$stepped" >>"$work/flakes.txt"
sl patterns -- suite run "$work/strict.toml" --out "$work/p1" --skips "$work/patterns.txt" --flakes "$work/flakes.txt" -j 2
expect_rc patterns 0 # nothing skipped; the failure is a flake by the last line
[ "$(csvq "$work/p1/results.csv" status "$stepped")" = flake ] && pass \
    || fail "patterns: $stepped is $(csvq "$work/p1/results.csv" status "$stepped"), expected flake"
[ "$(rows "$work/p1/results.csv")" -eq 9 ] && ! grep -q ',skip,' "$work/p1/results.csv" && pass || fail "patterns: a case was skipped"
printf 'ok\na\0(\n' >"$work/nul.txt"
sl nul -- suite run "$work/strict.toml" --out "$work/p2" --skips "$work/nul.txt"
expect_error nul "nul.txt:2: 'a␀(' is not a regular expression"
write_small "$work/long-name.toml"
sed -i "0,/name = \"sphere\"/s//name = \"$(head -c 300 /dev/zero | tr '\0' s)\"/" "$work/long-name.toml"
sl long-name -- suite run "$work/long-name.toml" --out "$work/p3" --skips "$work/patterns.txt"
expect_error long-name "a part is 300 bytes, more than 200"

# --- 5. sizes and counts: memory and time linear in the file --------------------------------------
printf '.\n' >"$work/everything.txt" # skip every case: these measure reading, not drawing
head -c $((64 << 20)) /dev/zero | tr '\0' '\n' >"$work/blank.csv"
measure blank-baseline $((64 << 20)) $((256 + 2 * 64)) suite run "$work/strict.toml" --out "$work/c1" --baseline "$work/blank.csv" \
    --skips "$work/everything.txt"
expect_rc blank-baseline 0
head -c $((16 << 20)) /dev/zero | tr '\0' ',' >"$work/commas.csv"
measure commas $((16 << 20)) $((256 + 2 * 16)) suite run "$work/strict.toml" --out "$work/c2" --baseline "$work/commas.csv"
expect_error commas "commas.csv:1: more than 64 fields in a record"
shard blank-results
head -c $((128 << 20)) /dev/zero | tr '\0' '\n' >>"$work/blank-results/results.csv"
measure blank-results $((128 << 20)) $((256 + 2 * 128)) suite run "$work/strict.toml" --out "$work/blank-results" --resume --shard \
    "$(python3 -c 'import json, sys; print(json.load(open(sys.argv[1]))["shard"])' "$work/$bad/run.json")"
expect_error blank-results "fields, not 22"
rm -f "$work/blank.csv" "$work/commas.csv" "$work/blank-results/results.csv"
# 300,000 cases, every one skipped: each skip's row is not synced alone (a sync per row took
# minutes for this many).
python3 - "$work/many.toml" <<'EOF'
import sys
sizes = ",".join(f'"{w}x8"' for w in range(8, 8 + 300))
cameras = ",".join(f'"c{i}"' for i in range(1000))
text = f'name = "many"\n[defaults]\nmodes = ["phong"]\nsizes = [{sizes}]\ncameras = [{cameras}]\n'
text += "".join(f"[cameras.c{i}]\nview_direction = [1.0, {i / 1000}, 0.5]\n" for i in range(1000))
text += '[[models]]\nprocedural = "sphere:8"\nname = "s"\n'
open(sys.argv[1], "w").write(text)
EOF
measure many "$(stat -c %s "$work/many.toml")" 1024 suite run "$work/many.toml" --out "$work/c3" --skips "$work/everything.txt"
expect_rc many 0
[ "$(wc -l <"$work/c3/results.csv")" -eq 300001 ] && pass || fail "many: $(wc -l <"$work/c3/results.csv") lines in results.csv"
rm -rf "$work/c3"

# --- 6. commands printed for a shell: one case a line, whatever a path holds ----------------------
mkdir -p "$work/evil"
evil=$'teapot\n; touch PWNED #'
cp "$(dirname "${BASH_SOURCE[0]}")/../../assets/teapot.gltf" "$work/evil/$evil.gltf"
printf '[defaults]\nmodes = ["flat", "phong"]\n[[models]]\npath = "*.gltf"\n' >"$work/evil/suite.toml"
sl commands -- suite list "$work/evil/suite.toml" --commands
expect_rc commands 0
[ "$(wc -l <"$work/commands.out")" -eq 2 ] && pass || fail "commands: $(wc -l <"$work/commands.out") lines for 2 cases: $(cat "$work/commands.out")"
while IFS= read -r line; do
    # The line as a CI script runs it, with shadelab a function that records its model argument.
    (cd "$work/evil" && bash -c 'shadelab() { printf "%s" "$2" >"$1.arg"; }; '"$line")
done <"$work/commands.out"
[ ! -e "$work/evil/PWNED" ] && pass || fail "commands: a printed line ran the command the file name smuggled in"
[ "$(cat "$work/evil/compare.arg" 2>/dev/null)" = "$work/evil/$evil.gltf" ] && pass \
    || fail "commands: the line does not give the model's path back: $(cat "$work/evil/compare.arg" 2>/dev/null)"

# --- 7. what strangers' editors write --------------------------------------------------------------
printf '\xef\xbb\xbfcase,status\n%s,fail\n' "$stepped" >"$work/bom.csv"
sl bom -- suite run "$work/strict.toml" --out "$work/d1" --baseline "$work/bom.csv" -j 2
expect_rc bom 0 # the byte order mark is not part of the header: the failure is expected
[ "$(csvq "$work/d1/results.csv" status "$stepped")" = expected-fail ] && pass \
    || fail "bom: $stepped is $(csvq "$work/d1/results.csv" status "$stepped"), expected expected-fail"
# toml++ 3.3 meets undefined behaviour on such a code point (the fuzz test found it): refused first.
printf '\xc3\xa9 = 1\n' >"$work/accent.toml"
sl accent -- suite list "$work/accent.toml"
expect_error accent "accent.toml:1:1: U+00E9" "cannot read it safely"
printf 'name = "g"\ngoldens = "/tmp"\n[[models]]\nprocedural = "sphere:8"\n' >"$work/goldens.toml"
sl goldens -- suite run "$work/goldens.toml" --out "$work/d2" --update-goldens
expect_error goldens "goldens: '/tmp' is absolute: the goldens are a folder inside the suite's folder"

untouched "every command"
[ -n "$report" ] && printf '| case | outcome | input bytes | peak RSS | bound | wall |\n| --- | --- | ---: | ---: | ---: | ---: |\n%s' "$measured"
verdict hostile
