#!/usr/bin/env bash
# report.html (issue 42): suite run, suite merge and suite report write it; a real browser
# (Debian's chromium, headless, tests/suite/report_browser.py) opens it from the file and checks
# what a person sees: the counts, the filters hiding rows, the three images of a failing case
# loaded at the case's size, the magnifier following the pointer over the same pixel of all
# three, a stranger's markup shown as text and not run, and a report of 1,000 cases opening.
# The negative controls: an image removed is seen as not loaded; a report whose magnifier is
# off by a pixel fails the magnifier's checks.
# Usage: report_test.sh SHADELAB_BINARY SOURCE_DIR
set -u
shadelab=$1
source_dir=$(cd "$2" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# shellcheck source-path=SCRIPTDIR source=lib.sh
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
py=/usr/bin/python3
browser=$(dirname "${BASH_SOURCE[0]}")/report_browser.py
# in_browser NAME CHECK ARGS...: the browser's checks, each line of theirs in the log.
in_browser() {
    local name=$1
    shift
    if timeout -k 5 120 "$py" "$browser" "$@" >"$work/$name.browser" 2>&1; then
        pass
    else
        fail "$name: in the browser: $(grep -v '^ok:' "$work/$name.browser" | head -5)"
    fi
}

# --- a failing run: the assets held to zero thresholds (the plane is a step off the reference)
cat >"$work/strict.toml" <<TOML
name = "report"
[defaults]
modes = ["flat", "gouraud", "phong"]
thresholds = { fail = 0, failpercent = 0 }

[[models]]
path = "$source_dir/assets/*.gltf"

[[models]]
procedural = "sphere:8"
TOML
sl run -- suite run "$work/strict.toml" --out "$work/run" -j 2
expect_rc run 1
failed=$(csvq "$work/run/results.csv" status | grep -c ',fail$')
[ "$failed" -gt 0 ] && pass || fail "the strict run has no failing case to show"
missing=0
while IFS=, read -r name status; do
    [ "$status" = fail ] || continue
    for part in actual expected heatmaps; do
        is_png "$work/run/$part/$name.png" || missing=$((missing + 1))
    done
done < <(csvq "$work/run/results.csv" status)
[ "$missing" -eq 0 ] && pass || fail "$missing of a failing case's three pictures not written"
in_browser run failing "$work/run/report.html" "$work/run/results.csv"

# --- suite merge writes it for the merged run, with the shards' pictures carried along --------
for k in 1 2; do
    sl "shard$k" -- suite run "$work/strict.toml" --shard "$k/2" --out "$work/shard-$k" -j 2
done
sl merge -- suite merge "$work/shard-1" "$work/shard-2" --out "$work/merged"
expect_rc merge 1
in_browser merged failing "$work/merged/report.html" "$work/merged/results.csv"

# --- suite report: any results.csv, written elsewhere, linking back to the run's pictures -----
sl report -- suite report "$work/run/results.csv" -o "$work/elsewhere/page.html"
expect_rc report 0
grep -q 'src="../run/heatmaps/' "$work/elsewhere/page.html" && pass \
    || fail "suite report -o elsewhere: the pictures are not linked from there"
in_browser report failing "$work/elsewhere/page.html" "$work/run/results.csv" "$work/run"
sl report_missing -- suite report "$work/nowhere/results.csv" -o "$work/x.html"
expect_error report_missing "nowhere/results.csv"
[ ! -e "$work/x.html" ] && pass || fail "a refused suite report wrote its page"

# --- negative controls ---------------------------------------------------------------------
# An image removed after the page was written: the browser sees it not loaded.
cp -r "$work/run" "$work/broken"
first=$(csvq "$work/broken/results.csv" status | awk -F, '$2 == "fail" {print $1; exit}')
rm "$work/broken/actual/$first.png"
in_browser missing missing "$work/broken/report.html"
# A magnifier a pixel off (the script's zoom centre moved): the magnifier's checks fail.
sed 's/(px + 0.5) \* kZoom/(px + 1.5) * kZoom/' "$work/run/report.html" >"$work/run/off.html"
if grep -q '(px + 1.5)' "$work/run/off.html" \
    && ! timeout -k 5 120 "$py" "$browser" failing "$work/run/off.html" "$work/run/results.csv" \
        >"$work/off.browser" 2>&1 && grep -q "^FAIL: the heat map's lens shows" "$work/off.browser"; then
    pass
else
    fail "a magnifier a pixel off was not caught: $(grep -c '^FAIL' "$work/off.browser") failures"
fi

# --- a stranger's markup in a row: shown as text, never run ---------------------------------
"$py" - "$work/run/results.csv" "$work/hostile/results.csv" <<'PY'
import csv, os, sys
rows = list(csv.reader(open(sys.argv[1], newline="")))
os.makedirs(os.path.dirname(sys.argv[2]))
header, row = rows[0], rows[1]
row[header.index("status")] = "fail"
row[header.index("detail")] = ('<img src=x data-injected onerror="window.shadelabInjected=1">'
                               '</td></tr><script>window.shadelabInjected=1</script>')
csv.writer(open(sys.argv[2], "w", newline="")).writerows([header, row])
PY
sl hostile -- suite report "$work/hostile/results.csv" -o "$work/hostile/report.html"
expect_rc hostile 0
in_browser hostile hostile "$work/hostile/report.html"

# --- a report of 1,000 cases opens ------------------------------------------------------------
"$py" - "$work/run/results.csv" "$work/large/results.csv" <<'PY'
import csv, os, sys
rows = list(csv.reader(open(sys.argv[1], newline="")))
header, body = rows[0], rows[1:]
os.makedirs(os.path.dirname(sys.argv[2]))
out = [header]
for i in range(1000):
    row = list(body[i % len(body)])
    row[0] = f"model{i // 30}/{'/'.join(row[0].split('/')[1:])}-{i}"
    row[header.index("heatmap")] = ""
    out.append(row)
csv.writer(open(sys.argv[2], "w", newline="")).writerows(out)
PY
sl large -- suite report "$work/large/results.csv" -o "$work/large/report.html"
expect_rc large 0
in_browser large large "$work/large/report.html" "$work/large/results.csv"
grep '^opened' "$work/large.browser" || true

verdict "report"
