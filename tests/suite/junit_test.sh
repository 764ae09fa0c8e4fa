#!/usr/bin/env bash
# JUnit XML (issue 42): suite run and suite merge write junit.xml, suite junit turns a
# results.csv or failures.csv into it. Read back by an independent parser, Debian's
# python3-junitparser (Debian's own python: /usr/bin/python3): one testcase per case with the
# results.csv's counts, each status as CI systems show it, names escaped (a case named with
# <&">, detail with control bytes and bytes that are not UTF-8), --limit and --template applied.
# Usage: junit_test.sh SHADELAB_BINARY SOURCE_DIR
set -u
shadelab=$1
source_dir=$(cd "$2" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# shellcheck source-path=SCRIPTDIR source=lib.sh
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
py=/usr/bin/python3

# --- a run's junit.xml: the shipped suite, then its cases held to thresholds they fail ---------
suite=$source_dir/tests/suite/shipped.toml
sl run -- suite run "$suite" --out "$work/run" -j 2
expect_rc run 0
# The assets held to fail = 0: the ones a step apart from the reference fail, with a heat map.
cat >"$work/strict.toml" <<TOML
[defaults]
modes = ["gouraud", "phong"]
thresholds = { fail = 0, failpercent = 0 }

[[models]]
path = "$source_dir/assets/*.gltf"
TOML
sl strict -- suite run "$work/strict.toml" --out "$work/strict" -j 2
expect_rc strict 1
"$py" - "$work/run" "$work/strict" <<'PY' && pass || fail "a run's junit.xml against its results.csv (above)"
import csv, sys
from junitparser import JUnitXml, Failure, Error, Skipped
problems = []
for out in sys.argv[1:]:
    rows = list(csv.DictReader(open(out + "/results.csv")))
    xml = JUnitXml.fromfile(out + "/junit.xml")
    suites = list(xml)
    if len(suites) != 1: problems.append(f"{out}: {len(suites)} testsuites"); continue
    s = suites[0]
    cases = list(s)
    failing = [r for r in rows if r["status"] in ("fail", "unexpected-pass")]
    if s.tests != len(rows) or len(cases) != len(rows):
        problems.append(f"{out}: {s.tests} tests, {len(cases)} testcases, {len(rows)} rows")
    if s.failures != len(failing): problems.append(f"{out}: {s.failures} failures, {len(failing)} failing rows")
    names = [c.classname + "/" + c.name for c in cases]
    if names != [r["case"] for r in rows]: problems.append(f"{out}: testcase names are not the cases in order")
    byName = dict(zip(names, cases))
    for r in failing:
        c = byName[r["case"]]
        if not any(isinstance(x, Failure) and x.type == "fail" for x in c.result):
            problems.append(f"{out}: {r['case']} has no failure")
        if r["heatmap"] and f"[[ATTACHMENT|{r['heatmap']}]]" not in (c.system_out or ""):
            problems.append(f"{out}: {r['case']} does not attach {r['heatmap']}")
    props = {p.name: p.value for p in s.properties()}
    for key in ("shadelab_version", "date", "command_line", "machine", "driver:egl"):
        if not props.get(key): problems.append(f"{out}: no property {key}")
strict = list(csv.DictReader(open(sys.argv[2] + "/results.csv")))
if not any(r["status"] == "fail" for r in strict): problems.append("the strict run failed no case")
for p in problems: print("FAIL:", p)
sys.exit(1 if problems else 0)
PY

# --- suite junit on a stranger's results.csv: every status, hostile names, limit, template ---
"$py" - "$work/run/results.csv" "$work/hostile.csv" <<'PY' || fail "writing the hostile results.csv"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
header = list(rows[0].keys())
out = []
statuses = ["pass", "warn", "fail", "crash", "timeout", "skip", "expected-fail", "unexpected-pass", "flake", "fail"]
for i, status in enumerate(statuses):
    r = dict(rows[i])
    r["status"] = status
    r["detail"] = f"detail {i}" if status != "pass" else ""
    r["heatmap"] = ""
    out.append(r)
out[2]["case"] = 'm<&">/phong/egl/96x72/default'
out[2]["detail"] = 'a & b < c > "d" \x01 \x1b[31m'
out[3]["detail"] = "crashed: \udcff bytes"   # written below as a lone 0xff byte
with open(sys.argv[2], "w", newline="", encoding="utf-8", errors="surrogateescape") as f:
    w = csv.DictWriter(f, fieldnames=header)
    w.writeheader()
    w.writerows(out)
PY
sl junit -- suite junit "$work/hostile.csv" -o "$work/hostile.xml" --template 'https://ci.example/{{testcase}}.png' --name 'n<&>'
expect_rc junit 0
sl limited -- suite junit "$work/hostile.csv" -o "$work/limited.xml" --limit 1
expect_rc limited 0
"$py" - "$work/hostile.xml" "$work/limited.xml" <<'PY' && pass || fail "suite junit on a hostile results.csv (above)"
import sys
from junitparser import JUnitXml, Failure, Error, Skipped
problems = []
s = list(JUnitXml.fromfile(sys.argv[1]))[0]
cases = list(s)
if s.name != "n<&>": problems.append(f"testsuite name {s.name!r}")
if (s.tests, s.failures, s.errors, s.skipped) != (10, 3, 2, 2):
    problems.append(f"counts {(s.tests, s.failures, s.errors, s.skipped)}, expected (10, 3, 2, 2)")
hostile = cases[2]
if (hostile.classname, hostile.name) != ('m<&">', "phong/egl/96x72/default"):
    problems.append(f"the hostile name came back as {hostile.classname!r} {hostile.name!r}")
failure = [x for x in hostile.result if isinstance(x, Failure)]
if not failure or not failure[0].text.startswith('a & b < c > "d" \\x01 \\x1b[31m'):
    problems.append(f"the hostile detail came back as {failure[0].text if failure else None!r}")
if failure and "https://ci.example/m%3C%26%22%3E/phong/egl/96x72/default.png" not in failure[0].text:
    problems.append("the template's URL is not in the failure")
crash = [x for x in cases[3].result if isinstance(x, Error)]
if not crash or crash[0].type != "crash" or "\\xff" not in crash[0].text:
    problems.append(f"the crash: {[(x.type, x.text) for x in cases[3].result]}")
if "flake" not in (cases[8].system_out or "") or cases[8].result and any(isinstance(x, (Failure, Error)) for x in cases[8].result):
    problems.append("the flake is not a pass marked flake")
if not any(isinstance(x, Skipped) for x in cases[6].result): problems.append("expected-fail is not skipped")
# --limit 1: one failing testcase listed, the other four counted in a property.
lim = list(JUnitXml.fromfile(sys.argv[2]))[0]
listed = sum(1 for c in lim if any(isinstance(x, (Failure, Error)) for x in c.result))
props = {p.name: p.value for p in lim.properties()}
if listed != 1 or lim.tests != 6 or props.get("failures_not_listed") != "4":
    problems.append(f"--limit 1: {listed} failing listed, {lim.tests} tests, not listed {props.get('failures_not_listed')}")
for p in problems: print("FAIL:", p)
sys.exit(1 if problems else 0)
PY
# The negative control: the parser does read what it is given; the hostile name unescaped is
# refused.
sed 's/classname="m&lt;&amp;&quot;&gt;"/classname="m<&">"/' "$work/hostile.xml" >"$work/broken.xml"
! cmp -s "$work/hostile.xml" "$work/broken.xml" && ! "$py" -c 'import sys; from junitparser import JUnitXml; JUnitXml.fromfile(sys.argv[1])' "$work/broken.xml" 2>/dev/null \
    && pass || fail "an unescaped name was read without complaint"
# Bad input: a file that is not a results file, a missing one: one line, nothing written.
printf 'not,a,results,file\n' >"$work/not.csv"
sl notresults -- suite junit "$work/not.csv" -o "$work/never.xml"
expect_error notresults "$work/not.csv"
[ ! -e "$work/never.xml" ] && pass || fail "a refused suite junit wrote its output"
sl missing -- suite junit "$work/missing.csv" -o "$work/never.xml"
expect_error missing "$work/missing.csv"

verdict "junit"
