#!/usr/bin/env bash
# `shadelab suite run --shard K/N` (and deqp-runner's --fraction), `--durations` and `suite merge`
# as a CI job runs them: the shards of the shipped suite partition it, deterministically; GNU
# parallel runs the shards, the merge equals an unsharded run in any argument order; a split by
# an earlier run's durations balances the shards; what merge refuses, and its exit 1; what run
# refuses; --resume of another shard.
# Usage: shard_test.sh SHADELAB_BINARY SOURCE_DIR
set -u
shadelab=$1
source_dir=$(cd "$2" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
ulimit -c 0 # the abort hook's worker leaves no core file behind

# pass, fail, sl, expect_rc, expect_error, is_png, csvq, rows
# shellcheck source=lib.sh
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
# runjson DIR KEY: run.json's KEY of the run in DIR, a list one item a line.
runjson() {
    python3 -c '
import json, sys
v = json.load(open(sys.argv[1] + "/run.json"))[sys.argv[2]]
print("\n".join(map(str, v)) if isinstance(v, list) else v)' "$1" "$2" 2>/dev/null || echo "<no run.json $2 in $1>"
}
# balance DIR: a merged run's report.json merged.longest_over_mean, to two decimals.
balance() {
    python3 -c 'import json, sys; print("%.2f" % json.load(open(sys.argv[1] + "/report.json"))["merged"]["longest_over_mean"])' \
        "$1" 2>/dev/null || echo "<no merged.longest_over_mean in $1>"
}
# same_except FILE_A FILE_B CASE: the "case,status" lines of two csvq outputs differ in CASE's only.
same_except() { diff <(grep -v "^$3," "$1") <(grep -v "^$3," "$2") >/dev/null; }

find_parallel
# shards NAME DIR ARGS...: shards 1 to 4 of ARGS (a suite run's arguments, --shard {}/4 in
# them) two at a time, each under the watchdog, with --out DIR/K -j 1; their output in
# $work/NAME.out and .err, the exit code in $rc.
shards() {
    local name=$1 dir=$2 k args
    shift 2
    rm -rf "$work/tsv"
    if [ "$have_parallel" -eq 1 ]; then
        HOME=$work/home timeout -k 5 120 parallel --will-cite -q -j 2 \
            timeout -k 5 60 "$shadelab" "$@" --out "$dir/{}" -j 1 ::: 1 2 3 4 >"$work/$name.out" 2>"$work/$name.err"
        rc=$?
    else
        rc=0
        for k in 1 2 3 4; do
            args=("${@//\{\}/$k}")
            timeout -k 5 60 "$shadelab" "${args[@]}" --out "$dir/$k" -j 1 >>"$work/$name.out" 2>>"$work/$name.err" || rc=$?
        done
    fi
    if [ "$rc" -ne 0 ]; then fail "$name: the shards of $*: exit $rc: $(tail -3 "$work/$name.err")"; else pass; fi
}

suite=$source_dir/tests/suite/shipped.toml
# A small suite of this test's own (procedural scenes at 64x48, 9 cases): another suite, for the
# foreign shard and shards of another N.
write_small "$work/small.toml"

# --- the unsharded run, and the four shards through GNU parallel --------------------------------
sl list -- suite list "$suite"
expect_rc list 0
total=$(wc -l <"$work/list.out")
[ "$total" -eq 132 ] && pass || fail "suite list: $total cases, expected the shipped suite's 132"
sl base -- suite run "$suite" --out "$work/base" -j 2
expect_rc base 0
csvq "$work/base/results.csv" status >"$work/base.statuses"
[ "$(cut -d, -f1 "$work/base.statuses")" = "$(cat "$work/list.out")" ] && pass \
    || fail "the unsharded run: results.csv is not the suite's cases in suite order"

shards hash "$work/hash" suite run "$suite" --shard '{}/4'
for k in 1 2 3 4; do
    grep -q "^suite shipped shard $k/4: [0-9]* of 132 cases: .*; nothing unexpected$" "$work/hash.out" && pass \
        || fail "shard $k/4: no summary line 'suite shipped shard $k/4: M of 132 cases: ...': $(cat "$work/hash.out")"
done

# --- 1. the shards partition the suite, deterministically -----------------------------------------
: >"$work/all-shards"
for k in 1 2 3 4; do
    runjson "$work/hash/$k" names >"$work/hash$k.names"
    cat "$work/hash$k.names" >>"$work/all-shards"
    [ "$(runjson "$work/hash/$k" shard) $(runjson "$work/hash/$k" split) $(runjson "$work/hash/$k" cases)" = "$k/4 hash 132" ] \
        && pass || fail "shard $k/4: run.json says shard '$(runjson "$work/hash/$k" shard)', split '$(runjson "$work/hash/$k" split)', cases '$(runjson "$work/hash/$k" cases)'"
    [ "$(runjson "$work/hash/$k" hash)" = "$(runjson "$work/base" hash)" ] && pass \
        || fail "shard $k/4: run.json's hash $(runjson "$work/hash/$k" hash), the unsharded run's $(runjson "$work/base" hash)"
    # Its names are the suite's cases at its indices, in suite order, and what its results.csv holds.
    runjson "$work/hash/$k" indices | awk 'NR == FNR { name[FNR - 1] = $0; next } { print name[$0] }' "$work/list.out" - \
        >"$work/hash$k.at-indices"
    cmp -s "$work/hash$k.names" "$work/hash$k.at-indices" && pass \
        || fail "shard $k/4: run.json's names are not the suite's cases at its indices: $(diff "$work/hash$k.names" "$work/hash$k.at-indices" | head -3)"
    [ "$(csvq "$work/hash/$k/results.csv" case | cut -d, -f1)" = "$(cat "$work/hash$k.names")" ] && pass \
        || fail "shard $k/4: results.csv does not hold run.json's names, in order"
done
sort "$work/list.out" >"$work/list.sorted"
sort "$work/all-shards" >"$work/all-shards.sorted"
cmp -s "$work/list.sorted" "$work/all-shards.sorted" && pass \
    || fail "the four shards are not the suite, each case once: $(diff "$work/list.sorted" "$work/all-shards.sorted" | head -5 | tr '\n' ' ')"
[ -z "$(uniq -d "$work/all-shards.sorted")" ] && pass \
    || fail "a case in two shards: $(uniq -d "$work/all-shards.sorted" | head -3 | tr '\n' ' ')"
sizes=$(for k in 1 2 3 4; do wc -l <"$work/hash$k.names"; done | sort -n | tr '\n' ' ')
read -r smallest _ _ largest <<<"$sizes"
[ $((largest - smallest)) -le 1 ] && pass || fail "shard sizes $sizes: differ by more than 1"
# The same shard again (with two workers: the split is the suite's, not the run's), and by
# deqp-runner's options.
sl again -- suite run "$suite" --shard 2/4 --out "$work/again" -j 2
expect_rc again 0
runjson "$work/again" names >"$work/again.names"
cmp -s "$work/hash2.names" "$work/again.names" && pass \
    || fail "shard 2/4 twice: the names differ: $(diff "$work/hash2.names" "$work/again.names" | head -3 | tr '\n' ' ')"
sl fraction -- suite run "$suite" --fraction 4 --fraction-start 2 --out "$work/fraction" -j 2
expect_rc fraction 0
runjson "$work/fraction" names >"$work/fraction.names"
cmp -s "$work/hash2.names" "$work/fraction.names" && [ "$(runjson "$work/fraction" shard)" = 2/4 ] && pass \
    || fail "--fraction 4 --fraction-start 2 is not --shard 2/4 (run.json shard '$(runjson "$work/fraction" shard)'): $(diff "$work/hash2.names" "$work/fraction.names" | head -3 | tr '\n' ' ')"
grep -q "^suite shipped shard 2/4: $(wc -l <"$work/hash2.names") of 132 cases: " "$work/fraction.out" && pass \
    || fail "--fraction 4 --fraction-start 2: summary line: $(cat "$work/fraction.out")"
sl whole -- suite run "$suite" --shard 1/1 --out "$work/whole" -j 2
expect_rc whole 0
[ "$(runjson "$work/whole" names)" = "$(cat "$work/list.out")" ] && pass \
    || fail "--shard 1/1: run.json names $(runjson "$work/whole" names | wc -l) cases, not the whole suite in order"
[ "$(rows "$work/whole/results.csv")" -eq 132 ] && grep -q "^suite shipped: 132 cases: " "$work/whole.out" && pass \
    || fail "--shard 1/1: $(rows "$work/whole/results.csv") rows; summary: $(cat "$work/whole.out")"

# --- 2. the merge of the four equals the unsharded run ------------------------------------------
sl merge -- suite merge "$work/hash/1" "$work/hash/2" "$work/hash/3" "$work/hash/4" --out "$work/merged"
expect_rc merge 0
hash_balance=$(balance "$work/merged")
grep -q "^suite shipped: 4 shards merged: 132 cases: .*; the longest shard's summed case durations $hash_balance""x the mean; nothing unexpected$" \
    "$work/merge.out" && pass || fail "merge: summary line: $(cat "$work/merge.out")"
csvq "$work/merged/results.csv" status >"$work/merged.statuses"
cmp -s "$work/base.statuses" "$work/merged.statuses" && pass \
    || fail "merge: (case,status) differ from the unsharded run's: $(diff "$work/base.statuses" "$work/merged.statuses" | head -5 | tr '\n' ' ')"
[ "$(rows "$work/merged/failures.csv")" -eq 0 ] && pass || fail "merge: failures.csv holds $(csvq "$work/merged/failures.csv" status)"
# The merged junit.xml holds the 132 cases in the suite's order (tests/suite/junit_test.sh reads
# its contents with a JUnit parser).
grep -q '<testsuite name="shipped" tests="132" failures="0" errors="0" skipped="0"' "$work/merged/junit.xml" \
    && [ "$(grep -c '<testcase ' "$work/merged/junit.xml")" -eq 132 ] && pass || fail "merge: junit.xml: $(head -3 "$work/merged/junit.xml")"
# Each row keeps its own shard's provenance: the command line that ran it.
for k in 1 2 3 4; do sed "s|\$|,$k|" "$work/hash$k.names"; done >"$work/shard-of"
csvq "$work/merged/results.csv" command_line | awk -F, -v dir="$work/hash/" '
    NR == FNR { shard[$1] = $2; next }
    { line = substr($0, length($1) + 2)
      if (!($1 in shard) || index(line, " --shard " shard[$1] "/4 ") == 0 || index(line, " --out " dir shard[$1] " ") == 0) { print $1; exit 1 } }' \
    "$work/shard-of" - >"$work/provenance.wrong" && pass \
    || fail "merge: row $(cat "$work/provenance.wrong") does not keep its shard's command line: $(csvq "$work/merged/results.csv" command_line "$(cat "$work/provenance.wrong")")"
python3 - "$work/merged" "$work/hash" <<'EOF' && pass || fail "merge: report.json's merged or report.md's Shards table (above)"
import json, sys
merged, hashdir = sys.argv[1], sys.argv[2]
report = json.load(open(merged + "/report.json"))
m = report.get("merged", {})
problems = []
shards = [(s.get("folder"), s.get("shard"), s.get("cases")) for s in m.get("shards", [])]
want = [(f"{hashdir}/{k}", f"{k}/4", len(json.load(open(f"{hashdir}/{k}/run.json"))["names"])) for k in range(1, 5)]
if shards != want: problems.append(f"merged.shards {shards}, expected {want}")
if m.get("split") != "hash": problems.append(f"merged.split {m.get('split')!r}")
if not all(s.get("summed_case_seconds", 0) > 0 and s.get("provenance", {}).get("machine") for s in m.get("shards", [])):
    problems.append("a shard without summed_case_seconds or provenance")
if not report.get("complete") or report.get("results") != 132: problems.append("not complete, or results != 132")
md = open(merged + "/report.md").read()
table = md.split("## Shards", 1)[1] if "## Shards" in md else ""
if sum(1 for line in table.splitlines() if line.startswith(("| 1/4 ", "| 2/4 ", "| 3/4 ", "| 4/4 "))) != 4:
    problems.append("report.md: no Shards table with a row for each of the four shards")
for p in problems: print("  merge:", p)
sys.exit(1 if problems else 0)
EOF
sl reorder -- suite merge "$work/hash/4" "$work/hash/2" "$work/hash/1" "$work/hash/3" --out "$work/reordered"
expect_rc reorder 0
[ "$(csvq "$work/reordered/results.csv" status)" = "$(cat "$work/merged.statuses")" ] && pass \
    || fail "merge 4 2 1 3: the merged (case,status) differ from merge 1 2 3 4's"
cmp -s "$work/merged/results.csv" "$work/reordered/results.csv" && pass \
    || fail "merge 4 2 1 3: results.csv differs from merge 1 2 3 4's (rows or provenance)"

# --- 3. shards cut by the unsharded run's durations ---------------------------------------------
# The balance is a measurement (a second of cases here, some tens of ms a shard of noise), so it
# is printed, not asserted: speed goals live in measurements (docs/suite.md, "Shards"), never
# in a test a busy CI machine could fail. What is asserted is the split's rule, below.
shards durations "$work/durations" suite run "$suite" --shard '{}/4' --durations "$work/base/results.csv"
sl dmerge -- suite merge "$work/durations/1" "$work/durations/2" "$work/durations/3" "$work/durations/4" --out "$work/dmerged"
durations_balance=$(balance "$work/dmerged")
echo "suite shards: longest shard over the mean: split by hash $hash_balance, by durations $durations_balance"
expect_rc dmerge 0
csvq "$work/dmerged/results.csv" status >"$work/dmerged.statuses"
cmp -s "$work/base.statuses" "$work/dmerged.statuses" && pass \
    || fail "--durations merge: (case,status) differ from the unsharded run's: $(diff "$work/base.statuses" "$work/dmerged.statuses" | head -5 | tr '\n' ' ')"
[ "$(for k in 1 2 3 4; do runjson "$work/durations/$k" split; done | sort -u)" = durations ] \
    && [ "$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["merged"]["split"])' "$work/dmerged/report.json" 2>/dev/null)" = durations ] \
    && pass || fail "--durations: run.json or the merge's report.json does not say split durations"
# Longest first, each to the least loaded shard: with one case costing more than the rest
# together, shard 1/2 is that case alone (a fixed durations file: no timing in this one).
python3 - "$work/base/results.csv" "$work/heavy.csv" <<'EOF'
import csv, sys
rows = list(csv.reader(open(sys.argv[1], newline="")))
column = rows[0].index("duration_s")
for i, row in enumerate(rows[1:]):
    row[column] = "100" if i == 77 else "0.01"
csv.writer(open(sys.argv[2], "w", newline=""), lineterminator="\n").writerows(rows)
EOF
heavy=$(sed -n 78p "$work/list.out")
sl heavy -- suite run "$suite" --shard 1/2 --durations "$work/heavy.csv" --out "$work/heavy" -j 2
expect_rc heavy 0
[ "$(runjson "$work/heavy" names)" = "$heavy" ] && pass \
    || fail "--durations: the case of 100 s is not alone in shard 1/2: $(runjson "$work/heavy" names | head -3 | tr '\n' ' ')"

# --- 4. what merge refuses ----------------------------------------------------------------------
h=$work/hash
refused=$work/refused # every refused merge's --out: none may make it
sl missing -- suite merge "$h/1" "$h/2" "$h/4" --out "$refused"
expect_error missing "shard 3/4 is missing" "$(($(rows "$h/1/results.csv") + $(rows "$h/2/results.csv") + $(rows "$h/4/results.csv"))) of the suite's 132 cases"
sl twice -- suite merge "$h/1" "$h/2" "$h/3" "$h/3" --out "$refused"
expect_error twice "$h/3 and $h/3 both ran shard 3/4"
sl small -- suite run "$work/small.toml" --shard 2/4 --out "$work/small-2of4" -j 1
expect_rc small 0
sl foreign -- suite merge "$h/1" "$work/small-2of4" "$h/3" "$h/4" --out "$refused"
expect_error foreign "$work/small-2of4: ran another suite than $h/1" "case list hash"
mkdir -p "$work/cut" "$work/stopped" "$work/unended" "$work/alien"
cp -r "$h/3" "$work/cut/3"
python3 - "$work/cut/3/results.csv" <<'EOF'
import csv, sys
rows = list(csv.reader(open(sys.argv[1], newline="")))
csv.writer(open(sys.argv[1], "w", newline=""), lineterminator="\n").writerows(rows[:-1])
EOF
sl cut -- suite merge "$h/1" "$h/2" "$work/cut/3" "$h/4" --out "$refused"
expect_error cut "$work/cut/3" "$(($(wc -l <"$work/hash3.names") - 1)) of its shard's $(wc -l <"$work/hash3.names") cases: it was cut short"
cp -r "$h/4" "$work/stopped/4"
python3 - "$work/stopped/4/report.json" <<'EOF'
import json, sys
report = json.load(open(sys.argv[1]))
report["complete"] = False
json.dump(report, open(sys.argv[1], "w"), indent=2)
EOF
sl stopped -- suite merge "$h/1" "$h/2" "$h/3" "$work/stopped/4" --out "$refused"
expect_error stopped "$work/stopped/4" "stopped before its end" "--resume"
cp -r "$h/4" "$work/unended/4"
rm "$work/unended/4/report.json"
sl unended -- suite merge "$h/1" "$h/2" "$h/3" "$work/unended/4" --out "$refused"
expect_error unended "$work/unended/4" "no report.json" "--resume"
cp -r "$h/1" "$work/alien/1"
cp "$h/2/results.csv" "$work/alien/1/results.csv" # another shard's rows
sl alien -- suite merge "$work/alien/1" "$h/2" "$h/3" "$h/4" --out "$refused"
expect_error alien "$work/alien/1: results.csv holds $(head -1 "$work/hash2.names"), which is not one of its shard's cases"
sl half -- suite run "$work/small.toml" --shard 1/2 --out "$work/small-1of2" -j 1
expect_rc half 0
sl otherN -- suite merge "$work/small-1of2" "$work/small-2of4" --out "$refused"
expect_error otherN "$work/small-2of4: ran shard 2/4 split by hash, $work/small-1of2 shard 1/2 split by hash: shards of different splits"
sl mixed -- suite merge "$h/1" "$h/2" "$h/3" "$work/durations/4" --out "$refused"
expect_error mixed "$work/durations/4: ran shard 4/4 split by durations, $h/1 shard 1/4 split by hash: shards of different splits"
# Shards cut by different --durations files: every shard is there, not every case. The small
# suite by two fixed files: all cases alike (shard 2/2: every other case from the second), and
# the first case over the rest together (shard 1/2: it alone): five of the nine cases.
sl smalllist -- suite list "$work/small.toml"
python3 - "$work/small-1of2/results.csv" "$work/smalllist.out" "$work/even.csv" "$work/first.csv" <<'EOF'
import csv, sys
rows = list(csv.reader(open(sys.argv[1], newline="")))
column = rows[0].index("duration_s")
names = open(sys.argv[2]).read().split()
for out, first in ((sys.argv[3], "0.01"), (sys.argv[4], "100")):
    table = [rows[0]] + [[name] + rows[1][1:] for name in names]
    for i, row in enumerate(table[1:]):
        row[column] = first if i == 0 else "0.01"
    csv.writer(open(out, "w", newline=""), lineterminator="\n").writerows(table)
EOF
sl even -- suite run "$work/small.toml" --shard 2/2 --durations "$work/even.csv" --out "$work/even" -j 1
expect_rc even 0
sl first -- suite run "$work/small.toml" --shard 1/2 --durations "$work/first.csv" --out "$work/first" -j 1
expect_rc first 0
sl redurations -- suite merge "$work/first" "$work/even" --out "$refused"
expect_error redurations "5 of the suite's 9 cases" "different --durations files"
sl overwrite -- suite merge "$h/1" "$h/2" "$h/3" "$h/4" --out "$work/merged"
expect_error overwrite "--out $work/merged" "holds the results of a run"
mkdir -p "$work/empty"
sl notrun -- suite merge "$h/1" "$h/2" "$h/3" "$work/empty" --out "$refused"
expect_error notrun "$work/empty: not a suite run (no run.json)"
sl nofolder -- suite merge "$h/1" "$h/2" "$h/3" "$work/nothing-here" --out "$refused"
expect_error nofolder "$work/nothing-here: not a folder of a suite run"
sl mergedrun -- suite merge "$h/1" "$h/2" "$h/3" "$work/merged" --out "$refused" # a merge is no shard
expect_error mergedrun "$work/merged: not a suite run (no run.json)"
[ -e "$refused" ] && fail "a refused merge made its --out folder: $(ls "$refused")" || pass

# --- 5. a shard with an unexpected failure: the merge exits 1 -----------------------------------
victim=$(head -1 "$work/hash2.names")
sl fault "SHADELAB_SUITE_WORKER_FAULT=abort:$victim" -- suite run "$suite" --shard 2/4 --out "$work/fault/2" -j 1
expect_rc fault 1
sl fmerge -- suite merge "$h/1" "$work/fault/2" "$h/3" "$h/4" --out "$work/fmerged"
expect_rc fmerge 1
[ "$(csvq "$work/fmerged/failures.csv" status)" = "$victim,crash" ] && pass \
    || fail "merge of a shard with an abort on $victim: failures.csv holds '$(csvq "$work/fmerged/failures.csv" status | tr '\n' ' ')', expected '$victim,crash'"
grep -qF "1 unexpected, in $work/fmerged/failures.csv" "$work/fmerge.out" && pass || fail "merge of a crash: summary: $(cat "$work/fmerge.out")"
csvq "$work/fmerged/results.csv" status >"$work/fmerged.statuses"
[ "$(wc -l <"$work/fmerged.statuses")" -eq 132 ] && same_except "$work/base.statuses" "$work/fmerged.statuses" "$victim" && pass \
    || fail "merge of a crash: other cases changed: $(diff "$work/base.statuses" "$work/fmerged.statuses" | head -5 | tr '\n' ' ')"

# --- 6. what run refuses ------------------------------------------------------------------------
o=$work/no-run # no refused run may make it
sl k5 -- suite run "$suite" --out "$o" --shard 5/4
expect_error k5 "--shard '5/4'"
sl k0 -- suite run "$suite" --out "$o" --shard 0/4
expect_error k0 "--shard '0/4'"
sl n0 -- suite run "$suite" --out "$o" --shard 2/0
expect_error n0 "--shard '2/0'"
sl noslash -- suite run "$suite" --out "$o" --shard 2
expect_error noslash "--shard '2'"
sl letter -- suite run "$suite" --out "$o" --shard x/4
expect_error letter "--shard 'x/4'"
sl both -- suite run "$suite" --out "$o" --shard 1/4 --fraction 4
expect_error both "--shard" "--fraction"
sl start -- suite run "$suite" --out "$o" --fraction-start 2
expect_error start "--fraction-start" "--fraction N"
sl startpast -- suite run "$suite" --out "$o" --fraction 4 --fraction-start 5
expect_error startpast "--fraction-start 5"
sl alone -- suite run "$suite" --out "$o" --durations "$work/base/results.csv"
expect_error alone "--durations $work/base/results.csv" "--shard"
sl notcsv -- suite run "$suite" --out "$o" --shard 1/4 --durations "$suite"
expect_error notcsv "$suite: not a suite's results file"
sl nocsv -- suite run "$suite" --out "$o" --shard 1/4 --durations "$work/nothing.csv"
expect_error nocsv "$work/nothing.csv"
[ -e "$o" ] && fail "a refused run made its --out folder" || pass

# --- 7. --resume of another shard ---------------------------------------------------------------
mkdir -p "$work/resume"
cp -r "$h/1" "$work/resume/1"
sl other -- suite run "$suite" --shard 2/4 --resume --out "$work/resume/1" -j 1
expect_error other "--resume" "ran shard 1/4" "not shard 2/4"
cmp -s "$h/1/results.csv" "$work/resume/1/results.csv" && cmp -s "$h/1/run.json" "$work/resume/1/run.json" && pass \
    || fail "--resume of another shard: the refused run changed the folder"
# Its control: the same shard, by deqp-runner's name (--fraction-start defaults to 1), resumes.
sl same -- suite run "$suite" --fraction 4 --resume --out "$work/resume/1" -j 1
expect_rc same 0
[ "$(csvq "$work/resume/1/results.csv" status)" = "$(csvq "$h/1/results.csv" status)" ] && pass \
    || fail "--fraction 4 --resume of shard 1/4: results.csv changed"

verdict "suite shards"
