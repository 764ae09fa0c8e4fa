#!/usr/bin/env bash
# The shipped suite (tests/suite/shipped.toml: 132 cases, egl against the CPU reference) as CI
# runs it, and its negative control: the same cases with thresholds no pair of renderers can
# meet where they differ by a step must fail, with a heat map each.
# Usage: shipped_test.sh SHADELAB_BINARY SOURCE_DIR
set -u
shadelab=$1
source_dir=$(cd "$2" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# shellcheck source-path=SCRIPTDIR source=../support/harness.sh
source "$(dirname "${BASH_SOURCE[0]}")/../support/harness.sh"

suite=$source_dir/tests/suite/shipped.toml
timeout -k 5 170 "$shadelab" suite run "$suite" --out "$work/run" -j 2 >"$work/out" 2>"$work/err"
code=$?
cat "$work/out"
[ "$code" -eq 0 ] && pass || fail "suite run $suite: exit $code: $(cat "$work/err")"
# Every case ran, and none failed: pass or warn (llvmpipe and the reference a step apart on
# fewer pixels than compare's failpercent).
python3 - "$work/run" <<'PY' || fail "the shipped suite's results (above)"
import csv, json, sys
out = sys.argv[1]
rows = list(csv.DictReader(open(out + "/results.csv")))
problems = []
if len(rows) != 132: problems.append(f"{len(rows)} results, not 132")
if len({r["case"] for r in rows}) != len(rows): problems.append("a case recorded twice")
bad = [r["case"] + ":" + r["status"] for r in rows if r["status"] not in ("pass", "warn")]
if bad: problems.append("not pass or warn: " + " ".join(bad))
if any(not r["driver"].startswith("egl: ") for r in rows): problems.append("a row without egl's driver")
report = json.load(open(out + "/report.json"))
p = report["provenance"]
for key in ("shadelab_version", "date", "command_line", "machine"):
    if not p[key]: problems.append(f"report.json provenance.{key} is empty")
if "egl" not in p["drivers"]: problems.append("report.json names no egl driver")
if not report["complete"] or report["results"] != 132: problems.append("report.json: not a complete run of 132")
for problem in problems: print("FAIL:", problem)
sys.exit(1 if problems else 0)
PY
[ $? -eq 0 ] && pass

# Negative control: no difference allowed at all. The cases where the two renderers differ
# must now fail (exit 1), each with its heat map; the identical ones still pass.
sed -e 's/^thresholds = .*/thresholds = { fail = 0, failpercent = 0, hardfail = 0, warn = 0, warnpercent = 0 }/' \
    -e "s|\"\\.\\./\\.\\./assets|\"$source_dir/assets|" "$suite" >"$work/strict.toml"
grep -q '^thresholds = { fail = 0,' "$work/strict.toml" || fail "the strict copy of the suite kept its thresholds"
timeout -k 5 170 "$shadelab" suite run "$work/strict.toml" --out "$work/strict" -j 2 >"$work/out" 2>"$work/err"
code=$?
[ "$code" -eq 1 ] && pass || fail "the strict suite: exit $code, expected 1: $(tail -3 "$work/err")"
python3 - "$work/run" "$work/strict" <<'PY' && pass || fail "the strict suite's results"
import csv, os, sys
normal = {r["case"]: r for r in csv.DictReader(open(sys.argv[1] + "/results.csv"))}
strict = {r["case"]: r for r in csv.DictReader(open(sys.argv[2] + "/results.csv"))}
problems = []
differing = [c for c, r in normal.items() if float(r["max_error"]) > 0]
if not differing: problems.append("no case of the shipped suite differs: the control proves nothing")
for case, row in strict.items():
    want = "fail" if case in differing else "pass"
    if row["status"] != want: problems.append(f"{case}: {row['status']}, expected {want}")
    heatmap = os.path.join(sys.argv[2], row["heatmap"]) if row["heatmap"] else ""
    if want == "fail" and not (heatmap and os.path.isfile(heatmap) and open(heatmap, "rb").read(4) == b"\x89PNG"):
        problems.append(f"{case}: no heat map ({row['status']}: {row['detail']})")
failures = list(csv.DictReader(open(sys.argv[2] + "/failures.csv")))
if sorted(r["case"] for r in failures) != sorted(differing): problems.append("failures.csv is not the failing cases")
for problem in problems[:20]: print("FAIL:", problem)
print(f"strict control: {len(differing)} of {len(strict)} cases differ and fail")
sys.exit(1 if problems else 0)
PY

# Determinism (issue 42): the shipped suite's 132 cases, run twice in fresh workers, draw the
# same bytes every time (tests/suite/suite_test.sh has the negative control).
timeout -k 5 170 "$shadelab" suite determinism "$suite" --runs 2 -j 2 -o "$work/determinism.txt" >"$work/det.out" 2>"$work/det.err" \
    && grep -q "^suite shipped: 132 case(s) run 2 times cold; 0 drew different images$" "$work/det.out" \
    && pass || fail "determinism of the shipped suite: $(cat "$work/det.out" "$work/det.err" "$work/determinism.txt")"

verdict "shipped suite"
