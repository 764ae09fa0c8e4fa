#!/usr/bin/env bash
# `shadelab suite` as a user and a CI job run it: exit codes, the files of a run, baselines,
# skips and flakes, a crashing and a hanging worker contained, SIGTERM and --resume, goldens,
# agreement with the equivalent `shadelab compare`, and the shipped suite (docs/suite.md).
# Usage: suite_test.sh SHADELAB_BINARY SOURCE_DIR
set -u
shadelab=$1
source_dir=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
ulimit -c 0 # the abort hook's worker leaves no core file behind

# pass, fail, sl, expect_rc, expect_error, is_png, csvq, rows
# shellcheck source=lib.sh
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
# every_row_complete FILE: each record has results.csv's 22 fields and the file ends in a newline.
every_row_complete() {
    [ "$(tail -c 1 "$1" | od -An -tx1 | tr -d ' ')" = "0a" ] && python3 -c '
import csv, sys
rows = list(csv.reader(open(sys.argv[1], newline="")))
sys.exit(0 if len(rows) > 1 and all(len(r) == 22 for r in rows) else 1)' "$1"
}
# same_except FILE_A FILE_B CASE: the "case,status" lines of two csvq outputs differ in CASE's only.
same_except() { diff <(grep -v "^$3," "$1") <(grep -v "^$3," "$2") >/dev/null; }

# Workers run in process groups of their own, as "/proc/self/exe suite worker": neither the
# runner's process group nor its command line finds them, and a pattern on "suite worker" would
# also find other runs' workers (ctest -j). What a worker cannot shed is the environment it
# inherits: a run under check gets SUITE_TEST_MARK=<unique>, and marked_workers lists the live
# processes whose environment holds exactly that and whose command line is a suite worker.
marked_workers() {
    local file pid
    for file in $(grep -lzx -- "SUITE_TEST_MARK=$1" /proc/[0-9]*/environ 2>/dev/null); do
        pid=${file#/proc/}
        pid=${pid%/environ}
        tr '\0' ' ' <"/proc/$pid/cmdline" 2>/dev/null | grep -q ' suite worker' && echo "$pid"
    done
}

# --- the small suites this test writes (procedural scenes at 64x48: a few ms a case) -------------
write_small "$work/small.toml"
write_small "$work/strict.toml" 'thresholds = { fail = 0, failpercent = 0, hardfail = 0 }'
stepped=sphere/phong/egl/64x48/default

# --- 1. exit codes --------------------------------------------------------------------------------
sl ok -- suite run "$work/small.toml" --out "$work/ok" -j 2
expect_rc ok 0
grep -q "^suite small: 9 cases: .*; nothing unexpected$" "$work/ok.out" && pass || fail "ok: summary line: $(cat "$work/ok.out")"
csvq "$work/ok/results.csv" status >"$work/ok.statuses"
[ "$(grep -c ',\(pass\|warn\)$' "$work/ok.statuses")" -eq 9 ] && pass || fail "ok: not 9 pass/warn rows: $(cat "$work/ok.statuses")"
python3 -c 'import sys; sys.exit(0 if float(sys.argv[1]) > 0 else 1)' "$(csvq "$work/ok/results.csv" max_error "$stepped")" 2>/dev/null \
    && pass || fail "$stepped: max_error $(csvq "$work/ok/results.csv" max_error "$stepped"), expected > 0 (the strict suite's failure)"
[ "$(rows "$work/ok/failures.csv")" -eq 0 ] && pass || fail "ok: failures.csv has rows"

sl strict -- suite run "$work/strict.toml" --out "$work/strict" -j 2
expect_rc strict 1
[ "$(csvq "$work/strict/failures.csv" status)" = "$stepped,fail" ] && pass \
    || fail "strict: failures.csv: $(csvq "$work/strict/failures.csv" status)"
grep -qF "1 unexpected, in $work/strict/failures.csv" "$work/strict.out" && pass || fail "strict: summary: $(cat "$work/strict.out")"
heatmap=$(csvq "$work/strict/results.csv" heatmap "$stepped")
[ "$heatmap" = "heatmaps/$stepped.png" ] && is_png "$work/strict/$heatmap" && pass \
    || fail "strict: heat map '$heatmap' missing or not a PNG"
csvq "$work/strict/results.csv" status >"$work/strict.statuses"
same_except "$work/ok.statuses" "$work/strict.statuses" "$stepped" && pass || fail "strict: other cases changed status"

printf 'name = "typo"\n[defaults]\nmodez = ["flat"]\n[[models]]\nprocedural = "cube"\n' >"$work/typo.toml"
sl typo -- suite run "$work/typo.toml" --out "$work/typo"
expect_error typo "$work/typo.toml" "unknown key 'modez'" "did you mean 'modes'"
printf 'name = "noglob"\n[[models]]\npath = "nothing-here/*.gltf"\n' >"$work/noglob.toml"
sl noglob -- suite run "$work/noglob.toml" --out "$work/noglob"
expect_error noglob "$work/noglob.toml" "nothing-here/*.gltf" "matches no file"
printf 'name = "badsize"\n[defaults]\nsizes = ["64by48"]\n[[models]]\nprocedural = "cube"\n' >"$work/badsize.toml"
sl badsize -- suite run "$work/badsize.toml" --out "$work/badsize"
expect_error badsize "$work/badsize.toml" "64by48"
sl missing -- suite run "$work/missing.toml" --out "$work/missing"
expect_error missing "$work/missing.toml"
[ -e "$work/typo" ] || [ -e "$work/noglob" ] || [ -e "$work/badsize" ] || [ -e "$work/missing" ] \
    && fail "a refused suite left an --out folder" || pass

# --- 2. suite list: deterministic, in model/mode/backend/size/camera order ------------------------
cat >"$work/list.toml" <<'EOF'
name = "list"
[defaults]
modes = ["phong", "flat"]
backends = ["egl", "osmesa"]
sizes = ["64x48", "32x24"]
cameras = ["default", "side"]
[cameras.side]
view_direction = [1.0, -0.3, 0.25]
[[models]]
procedural = "torus:24"
name = "torus"
[[models]]
procedural = "cube"
name = "cube"
EOF
sl list1 -- suite list "$work/list.toml"
expect_rc list1 0
sl list2 -- suite list "$work/list.toml"
cmp -s "$work/list1.out" "$work/list2.out" && pass || fail "suite list: two runs differ"
for model in torus cube; do for mode in phong flat; do for backend in egl osmesa; do
    for size in 64x48 32x24; do for camera in default side; do
        echo "$model/$mode/$backend/$size/$camera"
    done; done
done; done; done >"$work/list.expected"
[ "$(wc -l <"$work/list1.out")" -eq $((2 * 2 * 2 * 2 * 2)) ] && pass || fail "suite list: $(wc -l <"$work/list1.out") cases, expected 32"
cmp -s "$work/list.expected" "$work/list1.out" && pass || fail "suite list: not in expansion order: $(diff "$work/list.expected" "$work/list1.out" | head -5)"

# --- 3. baseline ------------------------------------------------------------------------------
sl base -- suite run "$work/strict.toml" --out "$work/base" --baseline "$work/strict/failures.csv"
expect_rc base 0
[ "$(csvq "$work/base/results.csv" status "$stepped")" = expected-fail ] && pass \
    || fail "baseline: $stepped is $(csvq "$work/base/results.csv" status "$stepped"), expected expected-fail"
[ "$(csvq "$work/base/results.csv" expected "$stepped")" = fail ] && pass \
    || fail "baseline: expected column '$(csvq "$work/base/results.csv" expected "$stepped")', expected 'fail'"
[ "$(rows "$work/base/failures.csv")" -eq 0 ] && pass || fail "baseline: failures.csv still lists $(csvq "$work/base/failures.csv" status)"
printf 'case,status\nsphere/flat/egl/64x48/default,fail\n' >"$work/passing-baseline.csv"
sl upass -- suite run "$work/strict.toml" --out "$work/upass" --baseline "$work/passing-baseline.csv"
expect_rc upass 1
[ "$(csvq "$work/upass/failures.csv" status | sort)" = "$(printf '%s\n' "$stepped,fail" sphere/flat/egl/64x48/default,unexpected-pass | sort)" ] \
    && pass || fail "baseline of a passing case: failures.csv: $(csvq "$work/upass/failures.csv" status)"
printf '%s,crash\n' "$stepped" >"$work/crash-baseline.csv" # known to crash, fails: a new failure
sl other -- suite run "$work/strict.toml" --out "$work/other" --baseline "$work/crash-baseline.csv"
expect_rc other 1
[ "$(csvq "$work/other/results.csv" status "$stepped")" = fail ] && pass \
    || fail "baseline crash, case fails: $(csvq "$work/other/results.csv" status "$stepped"), expected fail"
printf 'case,status\n%s,pass\n' "$stepped" >"$work/pass-baseline.csv"
sl passbase -- suite run "$work/strict.toml" --out "$work/passbase" --baseline "$work/pass-baseline.csv"
expect_error passbase "$work/pass-baseline.csv:2" "'pass'"

# --- 4. skips and flakes --------------------------------------------------------------------------
printf '# the flat cases\n\n/flat/\n' >"$work/skips.txt"
sl skip -- suite run "$work/small.toml" --out "$work/skip" --skips "$work/skips.txt"
expect_rc skip 0
csvq "$work/skip/results.csv" status >"$work/skip.statuses"
sed 's|^\([^,]*/flat/[^,]*\),.*|\1,skip|' "$work/ok.statuses" >"$work/skip.expected"
cmp -s "$work/skip.expected" "$work/skip.statuses" && pass || fail "skips: $(diff "$work/skip.expected" "$work/skip.statuses")"
# Not run: no pixels compared, no driver, no time.
[ "$(csvq "$work/skip/results.csv" pixels | grep /flat/ | grep -vc ',$')" -eq 0 ] \
    && [ "$(csvq "$work/skip/results.csv" driver | grep /flat/ | grep -vc ',$')" -eq 0 ] \
    && [ "$(csvq "$work/skip/results.csv" duration_s | grep /flat/ | grep -vc ',0*\.\?0*$')" -eq 0 ] \
    && pass || fail "skips: a skipped case was run: $(grep /flat/ "$work/skip/results.csv" | head -1)"
printf '^sphere/phong/\n' >"$work/flakes.txt"
sl flake -- suite run "$work/strict.toml" --out "$work/flake" --flakes "$work/flakes.txt"
expect_rc flake 0
[ "$(csvq "$work/flake/results.csv" status "$stepped")" = flake ] && pass \
    || fail "flakes: $stepped is $(csvq "$work/flake/results.csv" status "$stepped"), expected flake"
printf '# a comment\n\n(\n' >"$work/broken.txt"
sl broken -- suite run "$work/small.toml" --out "$work/broken" --skips "$work/broken.txt"
expect_error broken "$work/broken.txt:3" "not a regular expression"
sl broken2 -- suite run "$work/small.toml" --out "$work/broken2" --flakes "$work/broken.txt"
expect_error broken2 "$work/broken.txt:3"

# --- 5. a crashing worker is contained ----------------------------------------------------------
victim=torus/gouraud/egl/64x48/default
sl crash "SHADELAB_SUITE_WORKER_FAULT=abort:$victim" -- suite run "$work/small.toml" --out "$work/crash" -j 2
expect_rc crash 1
[ "$(csvq "$work/crash/results.csv" status "$victim")" = crash ] && pass \
    || fail "abort hook: $victim is $(csvq "$work/crash/results.csv" status "$victim"), expected crash"
csvq "$work/crash/results.csv" detail "$victim" | grep -q SIGABRT && pass \
    || fail "abort hook: detail '$(csvq "$work/crash/results.csv" detail "$victim")' does not name SIGABRT"
csvq "$work/crash/results.csv" status >"$work/crash.statuses"
[ "$(wc -l <"$work/crash.statuses")" -eq 9 ] && same_except "$work/ok.statuses" "$work/crash.statuses" "$victim" \
    && pass || fail "abort hook: other cases changed: $(diff "$work/ok.statuses" "$work/crash.statuses")"

# --- 5b. flakes found by rerunning (--reruns, issue 42) ------------------------------------------
# A fault that fails one run in three: the first run fails, its rerun in a fresh worker passes,
# so the case is a flake with "1 of 2 runs failed" and the run passes.
sl flaky "SHADELAB_SUITE_WORKER_FAULT=fail-every:3:$victim" -- suite run "$work/small.toml" --out "$work/flaky" -j 2 --reruns 3
expect_rc flaky 0
[ "$(csvq "$work/flaky/results.csv" status "$victim")" = flake ] \
    && csvq "$work/flaky/results.csv" detail "$victim" | grep -q "^flake: 1 of 2 runs failed, passed on rerun 1; first: test-only fault" \
    && pass || fail "--reruns: $victim is $(csvq "$work/flaky/results.csv" status "$victim"): $(csvq "$work/flaky/results.csv" detail "$victim")"
grep -q '<flakyFailure type="flake"' "$work/flaky/junit.xml" && pass || fail "--reruns: junit.xml has no flakyFailure"
csvq "$work/flaky/results.csv" status >"$work/flaky.statuses"
same_except "$work/ok.statuses" "$work/flaky.statuses" "$victim" && pass \
    || fail "--reruns: other cases changed: $(diff "$work/ok.statuses" "$work/flaky.statuses")"
# The negative control: a case that fails every run stays a failure, every run counted.
sl always "SHADELAB_SUITE_WORKER_FAULT=fail-every:1:$victim" -- suite run "$work/small.toml" --out "$work/always" -j 2 --reruns 3
expect_rc always 1
[ "$(csvq "$work/always/results.csv" status "$victim")" = fail ] \
    && csvq "$work/always/results.csv" detail "$victim" | grep -q "^4 of 4 runs failed: test-only fault" \
    && pass || fail "--reruns: an always failing $victim is $(csvq "$work/always/results.csv" status "$victim"): $(csvq "$work/always/results.csv" detail "$victim")"
# Without --reruns the one-in-three fault is a plain failure.
sl norerun "SHADELAB_SUITE_WORKER_FAULT=fail-every:3:$victim" -- suite run "$work/small.toml" --out "$work/norerun" -j 2
expect_rc norerun 1
sl badreruns -- suite run "$work/small.toml" --out "$work/badreruns" --reruns 101
expect_error badreruns "--reruns 101: must be between 0 and 100"

# --- 5c. determinism: the cases run cold several times, differing bytes listed as flakes -------
sl determinism -- suite determinism "$work/small.toml" --runs 2 -o "$work/determinism.txt" -j 2
expect_rc determinism 0
grep -q "^# shadelab suite determinism: 2 cold runs, 0 case(s) whose images differ$" "$work/determinism.txt" \
    && ! grep -qv '^#' "$work/determinism.txt" && pass || fail "determinism of the small suite: $(cat "$work/determinism.txt")"
# The negative control: a case whose image differs from one worker to the next is listed, with
# its rate, as a pattern --flakes reads back (and that then makes its failure a flake).
sl vary "SHADELAB_SUITE_WORKER_FAULT=vary:$victim" -- suite determinism "$work/small.toml" --runs 3 -o "$work/vary.txt" -j 2
expect_rc vary 1
grep -q "^# rate 0.667 (3 different images in 3 runs), egl: OpenGL ES" "$work/vary.txt" \
    && [ "$(grep -v '^#' "$work/vary.txt")" = "^torus/gouraud/egl/64x48/default\$" ] \
    && pass || fail "determinism with a varying case: $(cat "$work/vary.txt")"
sl readback "SHADELAB_SUITE_WORKER_FAULT=fail-every:1:$victim" -- suite run "$work/small.toml" --out "$work/readback" -j 2 --flakes "$work/vary.txt"
expect_rc readback 0
[ "$(csvq "$work/readback/results.csv" status "$victim")" = flake ] && pass || fail "--flakes of determinism's file: $victim is $(csvq "$work/readback/results.csv" status "$victim")"
sl determinism1 -- suite determinism "$work/small.toml" --runs 1 -o "$work/never.txt"
expect_error determinism1 "--runs 1: must be between 2 and 1000"

# --- 6. a hanging worker is contained --------------------------------------------------------
mark=$$-$RANDOM-timeout
start=$(date +%s)
sl hang "SHADELAB_SUITE_WORKER_FAULT=sleep:$victim" "SUITE_TEST_MARK=$mark" -- \
    suite run "$work/small.toml" --out "$work/hang" -j 2 --timeout 2
seconds=$(($(date +%s) - start))
expect_rc hang 1
[ "$seconds" -le 30 ] && pass || fail "sleep hook: the run took $seconds s with --timeout 2"
[ "$(csvq "$work/hang/results.csv" status "$victim")" = timeout ] && pass \
    || fail "sleep hook: $victim is $(csvq "$work/hang/results.csv" status "$victim"), expected timeout"
csvq "$work/hang/results.csv" status >"$work/hang.statuses"
[ "$(wc -l <"$work/hang.statuses")" -eq 9 ] && same_except "$work/ok.statuses" "$work/hang.statuses" "$victim" \
    && pass || fail "sleep hook: other cases changed: $(diff "$work/ok.statuses" "$work/hang.statuses")"
left=$(marked_workers "$mark")
[ -z "$left" ] && pass || fail "sleep hook: workers left running: $left"

# --- 7. SIGTERM, then --resume ------------------------------------------------------------------
# One worker, hanging on the fourth case: the first three are recorded, then the run waits.
mark=$$-$RANDOM-sigterm
sleeper=torus/flat/egl/64x48/default
SHADELAB_SUITE_WORKER_FAULT=sleep:$sleeper SUITE_TEST_MARK=$mark \
    timeout -k 5 60 "$shadelab" suite run "$work/small.toml" --out "$work/stop" -j 1 --timeout 100 \
    >"$work/stop.out" 2>"$work/stop.err" &
watchdog=$!
for _ in $(seq 200); do
    [ -f "$work/stop/results.csv" ] && [ "$(wc -l <"$work/stop/results.csv")" -ge 4 ] && [ -n "$(marked_workers "$mark")" ] && break
    sleep 0.1
done
[ -n "$(marked_workers "$mark")" ] && pass || fail "SIGTERM: no marked worker seen while the run waits (the detector is blind)"
runner=$(pgrep -P "$watchdog")
if [ -n "$runner" ]; then kill -TERM "$runner"; else fail "SIGTERM: no runner under timeout $watchdog"; fi
wait "$watchdog"
rc=$?
rm -rf "$work/tsv"
[ "$rc" -eq 143 ] && pass || fail "SIGTERM: exit $rc, expected 143: $(cat "$work/stop.err")"
every_row_complete "$work/stop/results.csv" && pass || fail "SIGTERM: results.csv has incomplete lines: $(cat "$work/stop/results.csv")"
[ "$(csvq "$work/stop/results.csv" status | cut -d, -f1)" = "$(printf '%s\n' sphere/flat/egl/64x48/default sphere/gouraud/egl/64x48/default "$stepped")" ] \
    && pass || fail "SIGTERM: results.csv holds $(csvq "$work/stop/results.csv" status | tr '\n' ' '), expected the three sphere cases"
python3 -c 'import json,sys; sys.exit(0 if json.load(open(sys.argv[1]))["complete"] is False else 1)' "$work/stop/report.json" 2>/dev/null \
    && pass || fail "SIGTERM: report.json does not say complete false"
grep -q -- "--resume" "$work/stop.err" && pass || fail "SIGTERM: stderr does not say how to resume: $(cat "$work/stop.err")"
left=$(marked_workers "$mark")
[ -z "$left" ] && pass || fail "SIGTERM: workers left running: $left"
sl again -- suite run "$work/small.toml" --out "$work/stop"
expect_error again "$work/stop" "--resume"
sl othersuite -- suite run "$work/strict.toml" --out "$work/stop" --resume # the same names, other thresholds
expect_error othersuite "--resume" "another suite"
sl resume -- suite run "$work/small.toml" --out "$work/stop" --resume
expect_rc resume 0
csvq "$work/stop/results.csv" status >"$work/stop.statuses"
cmp -s "$work/ok.statuses" "$work/stop.statuses" && pass || fail "--resume: results differ from an uninterrupted run: $(diff "$work/ok.statuses" "$work/stop.statuses")"
# The three recorded cases were kept, not run again: their command line is the first run's.
[ "$(csvq "$work/stop/results.csv" command_line | grep -c -- '--resume$')" -eq 6 ] && pass \
    || fail "--resume: $(csvq "$work/stop/results.csv" command_line | grep -c -- '--resume$') rows from the resumed run, expected 6"
python3 -c 'import json,sys; sys.exit(0 if json.load(open(sys.argv[1]))["complete"] is True else 1)' "$work/stop/report.json" 2>/dev/null \
    && pass || fail "--resume: report.json does not say complete true"

# --- 8. goldens -----------------------------------------------------------------------------------
mkdir -p "$work/gold"
cat >"$work/gold/gold.toml" <<'EOF'
name = "gold"
goldens = "stored"
[defaults]
modes = ["flat", "gouraud", "phong"]
against = "golden"
sizes = ["64x48"]
[[models]]
procedural = "sphere:16"
name = "sphere"
EOF
golden_cases="sphere/flat/egl/64x48/default sphere/gouraud/egl/64x48/default $stepped"
sl nogold -- suite run "$work/gold/gold.toml" --out "$work/nogold"
expect_rc nogold 1
[ "$(csvq "$work/nogold/results.csv" status | grep -c ',fail$')" -eq 3 ] && pass \
    || fail "no goldens: $(csvq "$work/nogold/results.csv" status | tr '\n' ' '), expected 3 fail"
[ "$(csvq "$work/nogold/results.csv" detail | grep -c 'no golden')" -eq 3 ] && pass \
    || fail "no goldens: details $(csvq "$work/nogold/results.csv" detail)"
sl update -- suite run "$work/gold/gold.toml" --out "$work/update" --update-goldens
expect_rc update 0
for c in $golden_cases; do
    is_png "$work/gold/stored/$c.png" && pass || fail "--update-goldens: no golden PNG at stored/$c.png"
done
sl golden -- suite run "$work/gold/gold.toml" --out "$work/golden"
expect_rc golden 0
[ "$(csvq "$work/golden/results.csv" status | grep -c ',pass$')" -eq 3 ] && pass \
    || fail "goldens: $(csvq "$work/golden/results.csv" status | tr '\n' ' '), expected 3 pass"
cp "$work/gold/stored/sphere/flat/egl/64x48/default.png" "$work/gold/stored/$stepped.png"
sl wronggold -- suite run "$work/gold/gold.toml" --out "$work/wronggold"
expect_rc wronggold 1
[ "$(csvq "$work/wronggold/results.csv" status | tr '\n' ' ')" = "sphere/flat/egl/64x48/default,pass sphere/gouraud/egl/64x48/default,pass $stepped,fail " ] \
    && pass || fail "a wrong golden: $(csvq "$work/wronggold/results.csv" status | tr '\n' ' ')"
is_png "$work/wronggold/heatmaps/$stepped.png" && pass || fail "a wrong golden: no heat map"

# --- 10. the shipped suite --------------------------------------------------------------------
sl shipped -- suite run "$source_dir/tests/suite/shipped.toml" --out "$work/shipped" -j 2
expect_rc shipped 0
[ "$(rows "$work/shipped/results.csv")" -eq 132 ] && pass || fail "shipped: $(rows "$work/shipped/results.csv") rows, expected 132"
[ "$(csvq "$work/shipped/results.csv" status | grep -vc ',\(pass\|warn\)$')" -eq 0 ] && pass \
    || fail "shipped: $(csvq "$work/shipped/results.csv" status | grep -v ',\(pass\|warn\)$' | head -5)"
python3 - "$work/shipped/report.json" <<'EOF' && pass || fail "shipped: report.json's provenance is incomplete"
import json, sys
p = json.load(open(sys.argv[1]))["provenance"]
keys = ["shadelab_version", "date", "command_line", "machine"]
sys.exit(0 if all(isinstance(p.get(k), str) and p[k] for k in keys) and p.get("drivers", {}).get("egl") else 1)
EOF
[ "$(csvq "$work/shipped/results.csv" driver | grep -vc '^[^,]*,egl: ')" -eq 0 ] && pass \
    || fail "shipped: driver column: $(csvq "$work/shipped/results.csv" driver | grep -v '^[^,]*,egl: ' | head -3)"

# --- 9. a case is the compare command `suite list --commands` prints for it ----------------------
sl names -- suite list "$source_dir/tests/suite/shipped.toml"
sl commands -- suite list "$source_dir/tests/suite/shipped.toml" --commands
paste -d '|' "$work/names.out" "$work/commands.out" >"$work/commands.by-name"
# A file's case, a failing pixel's (BoxTextured: 5 steps at one pixel), a procedural one from
# the side camera, a warning one; a procedural model is named sphere:24 or sphere-24.
for pattern in 'BoxTextured/flat/egl/96x72/default' 'sphere[-:]24/phong/egl/160x120/side' 'plane[-:]8/gouraud/egl/96x72/default'; do
    c=$(grep -E "^$pattern\$" "$work/names.out")
    line=$(grep -E "^$pattern[|]shadelab compare " "$work/commands.by-name" | cut -d '|' -f 2-)
    if [ -z "$c" ] || [ -z "$line" ]; then fail "suite list --commands: no compare command for $pattern"; continue; fi
    eval "set -- ${line#shadelab }"
    sl equivalent -- "$@" --json
    [ "$rc" -le 1 ] || { fail "$line --json: exit $rc: $(cat "$work/equivalent.err")"; continue; }
    python3 - "$work/equivalent.out" "$work/shipped/results.csv" "$c" <<'EOF' && pass || fail "$c: the suite and '$line' disagree"
import csv, json, sys
compare = json.load(open(sys.argv[1]))
row = [r for r in csv.DictReader(open(sys.argv[2], newline="")) if r["case"] == sys.argv[3]][0]
status = {"PASS": "pass", "WARNING": "warn", "FAIL": "fail"}[compare["result"]]
ok = (float(row["max_error"]) == compare["max_error"] and int(row["failing_pixels"]) == compare["failing_pixels"]
      and row["status"] == status)
if not ok:
    print(f"suite: {row['status']} max_error {row['max_error']} failing_pixels {row['failing_pixels']}; "
          f"compare: {compare['result']} max_error {compare['max_error']} failing_pixels {compare['failing_pixels']}")
sys.exit(0 if ok else 1)
EOF
done

verdict suite
