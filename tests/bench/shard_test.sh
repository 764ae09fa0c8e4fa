#!/usr/bin/env bash
# `shadelab bench --shard K/N` as a CI job runs it: GNU parallel measures three shards of a small
# matrix (whole groups, a scene at a tessellation) with one shared --exact-dir; a rerun reads the
# exact images instead of computing them; `bench --merge` in any order equals the unsharded run
# on every accuracy column, keeps each row's shard provenance, and its report (and --from's)
# compares frame times only within a shard; the cut by --durations; what --merge, --from,
# --shard and --exact-dir refuse, each in one line with exit 2 and nothing written.
# Usage: shard_test.sh SHADELAB
set -uo pipefail
shadelab=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# pass, fail, sl, expect_rc, expect_error, is_png
# shellcheck source-path=SCRIPTDIR source=../suite/lib.sh
source "$(dirname "${BASH_SOURCE[0]}")/../suite/lib.sh"

# The matrix: 2 scenes at 3 tessellations, so 6 groups (2 a shard), 60 cells; gouraud and phong
# on the sphere, so the report's Gouraud-against-Phong reading appears. About 8 s unsharded here.
# shellcheck disable=SC2054 # the commas are shadelab's list separators
M=(--scenes sphere,plane --modes flat,gouraud,phong,auto --budgets 2 --tessellations 8,16,32
   --backends egl,cpu --precisions highp --sizes 64x48 --frames 2 --repeats 1 --no-progress)
# A one-cell matrix that needs the sphere's exact image at 64x48 (the same samples and
# shininess as M's): the --exact-dir refusals, and their control.
TINY=(--scenes sphere --modes phong --tessellations 8 --backends cpu --precisions highp
      --sizes 64x48 --frames 1 --repeats 1 --no-progress)

# q COMMAND ARGS...: the bench.json checks, in python; a problem is printed (one line) with exit 1.
q=$work/q.py
cat >"$q" <<'EOF'
import copy, csv, json, os, re, sys

KEY = ["scene", "mode", "tessellation", "backend", "precision", "interpolation", "lights", "budget",
       "width", "height"]
ACCURACY = ["rmse", "max_error", "p99_error", "highlight_rmse", "interior_rmse", "triangles",
            "covered_pixels", "auto_mix", "oracle_mix", "phong_max_error", "silhouette_mismatch_pixels"]


def load(path):
    return json.load(open(path + "/bench.json" if os.path.isdir(path) else path))


def group(row):
    return f"{row['scene']}:{row['tessellation']}"


def shard_of(d):  # group -> "K/N" of the record holding it
    return {g["group"]: s["shard"] for s in d["shards"] for g in s["groups"]}


def cell(row):
    return " ".join(str(row.get(k)) for k in ("scene", "tessellation", "mode", "backend", "interpolation", "budget"))


def excepthook(kind, value, trace):  # a missing or broken file: one line, not a traceback
    print(f"{kind.__name__}: {value}".replace("\n", " "))
    sys.exit(1)


sys.excepthook = excepthook
problems = []
cmd, args = sys.argv[1], sys.argv[2:]
if cmd == "groups":  # FILE: the groups of its shard records, one a line
    for s in load(args[0])["shards"]:
        for g in s["groups"]:
            print(g["group"])
elif cmd == "whole":  # FILE K/N SPLIT: one record, of K/N and SPLIT; every row in its groups, every group rowed
    d = load(args[0])
    if len(d["shards"]) != 1:
        problems.append(f"{len(d['shards'])} shard records, expected 1")
    else:
        s = d["shards"][0]
        if (s.get("shard"), s.get("split")) != (args[1], args[2]):
            problems.append(f"record says shard {s.get('shard')} split {s.get('split')}, expected {args[1]} {args[2]}")
        mine = [g["group"] for g in s["groups"]]
        if not mine:
            problems.append("its record lists no group")
        rowed = {group(r) for r in d["rows"]}
        strays = sorted(rowed - set(mine))
        if strays:
            problems.append(f"rows of groups its record does not list: {strays}")
        if set(mine) - rowed:
            problems.append(f"groups without a row: {sorted(set(mine) - rowed)}")
        if any(g["seconds"] <= 0 for g in s["groups"]):
            problems.append("a group of 0 seconds")
elif cmd == "same-rows":  # A B: the same cells in the same order, equal on every accuracy column
    a, b = load(args[0])["rows"], load(args[1])["rows"]
    if len(a) != len(b):
        problems.append(f"{len(a)} rows against {len(b)}")
    for i, (x, y) in enumerate(zip(a, b)):
        for k in KEY + ACCURACY:
            if x.get(k) != y.get(k):
                problems.append(f"row {i} ({cell(x)}): {k} {x.get(k)!r} against {y.get(k)!r}")
                break
        if problems:
            break
elif cmd == "read":  # FILE: every exact image it lists was read (0 seconds), not computed
    images = load(args[0])["exact_images"]
    if not images:
        problems.append("no exact_images")
    computed = [f"{e['scene']}-{e['width']}x{e['height']}: {e['seconds']} s" for e in images if e["seconds"] != 0]
    if computed:
        problems.append(f"computed, not read: {computed}")
elif cmd == "same-but-provenance":  # A B: equal JSON but the merge's own date and command line
    a, b = load(args[0]), load(args[1])
    for d in (a, b):
        for k in ("date", "command_line"):
            d["provenance"].pop(k, None)
    for k in sorted(set(a) | set(b)):
        if a.get(k) != b.get(k):
            problems.append(f"'{k}' differs")
elif cmd == "csv-provenance":  # DIR: each bench.csv row's machine/date/command_line are its shard's
    d = load(args[0])
    records = {s["shard"]: s["provenance"] for s in d["shards"]}
    owner = shard_of(d)
    rows = list(csv.DictReader(open(args[0] + "/bench.csv", newline="")))
    if len(rows) != len(d["rows"]) or not rows:
        problems.append(f"bench.csv holds {len(rows)} rows, bench.json {len(d['rows'])}")
    for r in rows:
        k = owner.get(group(r))
        if k is None:
            problems.append(f"row {cell(r)}: its group is in no shard record")
            break
        for column in ("machine", "date", "command_line"):
            if r[column] != records[k][column]:
                problems.append(f"row {cell(r)}: {column} {r[column]!r}, its shard {k}'s is {records[k][column]!r}")
                break
        if problems:
            break
    lines = [p["command_line"] for p in records.values()]
    if len(set(lines)) != len(lines):
        problems.append("two shards with one command line")
    for k, p in records.items():
        if f" --shard {k} " not in p["command_line"] + " ":
            problems.append(f"shard {k}'s command line does not say --shard {k}: {p['command_line']}")
elif cmd == "tables":  # REPORT FILE [unsharded]: the shard paragraph, its table and the shard column
    md = open(args[0]).read().splitlines()
    d = load(args[1])
    unsharded = len(args) > 2
    owner = shard_of(d)
    records = d["shards"]
    measured = [line for line in md if line.startswith("Measured in ")]
    if unsharded:
        if measured:
            problems.append(f"an unsharded run's report says '{measured[0][:40]}...'")
    elif not any(line.startswith(f"Measured in {len(records)} shards") for line in md):
        problems.append(f"no 'Measured in {len(records)} shards' paragraph")
    header = "| shard | machine | shadelab | date | groups | seconds |"
    if header in md:
        if unsharded:
            problems.append("an unsharded run's report has the shard table")
        else:
            i = md.index(header) + 2
            table = []
            while i < len(md) and md[i].startswith("|"):
                table.append([c.strip() for c in md[i].strip("|").split("|")])
                i += 1
            want = [[s["shard"], s["provenance"]["machine"], s["provenance"]["date"],
                     ", ".join(g["group"] for g in s["groups"])] for s in records]
            got = [[c[0], c[1], c[3], c[4]] for c in table if len(c) == 6]
            if got != want:
                problems.append(f"shard table rows (shard, machine, date, groups) {got}, expected {want}")
    elif not unsharded:
        problems.append("no shard table")
    scene, tables, cells, in_table = None, 0, 0, False
    for line in md:
        m = re.match(r"### (\w+) \(", line)
        if m:
            scene = m.group(1)
        if line.startswith("| mode | tessellation |"):
            tables += 1
            in_table = True
            if line.endswith("| shard |") == unsharded:
                problems.append(f"{scene}'s table header {'has' if unsharded else 'lacks'} the shard column: {line}")
        elif in_table and line.startswith("|"):
            c = [x.strip() for x in line.strip("|").split("|")]
            if unsharded or c[0].startswith("---"):
                continue
            cells += 1
            k = owner.get(f"{scene}:{c[1]}", "<no shard>")
            if c[-1] != k.split("/")[0]:
                problems.append(f"{scene} table, {c[0]} at {c[1]}: shard column '{c[-1]}', its group is in {k}")
                in_table = False
        else:
            in_table = False
    scenes = {r["scene"] for r in d["rows"]}
    if tables < len(scenes):
        problems.append(f"{tables} scene tables for scenes {sorted(scenes)}")
    if not unsharded and cells == 0:
        problems.append("no scene table row read")
elif cmd == "gouraud":  # REPORT FILE: the Gouraud reading gives frame times exactly where one shard
    # measured both rows; prints "N:same|different" for each Gouraud tessellation it names.
    md = open(args[0]).read()
    d = load(args[1])
    owner = shard_of(d)
    line = next((l for l in md.splitlines() if l.startswith("- **Gouraud against Phong.**")), None)
    coarsest = re.search(r"Phong at the coarsest tessellation, (\d+) segments", line or "")
    found = re.findall(r"Gouraud gets under it at \*\*(\d+) segments\*\* \(([^)]*)\)", line or "")
    if not line or not coarsest or not found:
        print("no Gouraud-against-Phong reading naming the coarsest Phong and a Gouraud tessellation")
        sys.exit(1)
    t0 = coarsest.group(1)

    def median(mode, t):  # the reading's frame time: the egl highp perspective row, to 2 decimals
        for r in d["rows"]:
            if (r["scene"], r["mode"], str(r["tessellation"]), r["backend"], r["interpolation"]) == \
                    ("sphere", mode, t, "egl", "perspective"):
                return f"{r['frame_ms_median']:.2f}"

    said = []
    for t, text in found:
        same = owner.get(f"sphere:{t0}") == owner.get(f"sphere:{t}") is not None
        said.append(f"{t}:{'same' if same else 'different'}")
        times = re.search(r"([\d.]+) ms a frame against Phong's ([\d.]+) ms", text)
        apart = "frame times not compared: measured in different shards" in text
        if same and (apart or not times):
            problems.append(f"sphere:{t0} and sphere:{t} in shard {owner.get(f'sphere:{t0}')}, yet '{text}'")
        elif same and times.groups() != (median("gouraud", t), median("phong", t0)):
            problems.append(f"'{text}': expected {median('gouraud', t)} ms against Phong's {median('phong', t0)} ms")
        elif not same and (times or not apart):
            problems.append(f"sphere:{t0} in {owner.get(f'sphere:{t0}')}, sphere:{t} in {owner.get(f'sphere:{t}')}, yet '{text}'")
    if problems:
        problems.insert(0, " ".join(said))
    else:
        print(" ".join(said))
elif cmd == "relayout":  # IN OUT GROUPS;GROUPS;...: IN's shard records holding these groups instead
    d = load(args[0])
    seconds = {g["group"]: g["seconds"] for s in d["shards"] for g in s["groups"]}
    layout = [part.split(",") for part in args[2].split(";")]
    assert len(layout) == len(d["shards"]) and sorted(sum(layout, [])) == sorted(seconds), layout
    for s, groups in zip(d["shards"], layout):
        s["groups"] = [{"group": g, "seconds": seconds[g]} for g in groups]
    os.makedirs(args[1], exist_ok=True)
    json.dump(d, open(args[1] + "/bench.json", "w"), indent=1)
elif cmd in ("drop-row", "frames", "as-shard-2", "relabel-split"):  # IN OUT: IN less its last row /
    d = load(args[0])  # with config frames 5 / its record relabelled shard 2/3 / its split "durations"
    if cmd == "drop-row":
        d["rows"].pop()
    elif cmd == "frames":
        d["config"]["frames"] = 5
    elif cmd == "relabel-split":
        d["shards"][0]["split"] = "durations"
    else:
        d["shards"][0]["shard"] = "2/3"
    os.makedirs(args[1], exist_ok=True)
    json.dump(d, open(args[1] + "/bench.json", "w"), indent=1)
if problems:
    print("; ".join(problems[:4]))
    sys.exit(1)
EOF
# check NAME WHAT q-ARGS...: the python check passes, or FAIL naming WHAT and its problem.
check() {
    local name=$1 what=$2 said
    shift 2
    if said=$(python3 "$q" "$@" 2>&1); then pass; else fail "$name: $what: $said"; fi
}

find_parallel # all three shards at once (so two may compute and write one exact image together)
# shards NAME PREFIX ARGS...: bench ARGS (with {} for K) as shards 1 to 3, --out PREFIX{}; their
# output in $work/NAME.out and .err; each exits 0 and says it is shard K/3.
shards() {
    local name=$1 prefix=$2 k
    shift 2
    if [ "$have_parallel" -eq 1 ]; then
        HOME=$work/home timeout -k 5 120 parallel --will-cite -q -j 3 \
            timeout -k 5 60 "$shadelab" bench "$@" --out "$prefix{}" ::: 1 2 3 >"$work/$name.out" 2>"$work/$name.err"
        rc=$?
    else
        rc=0
        for k in 1 2 3; do
            timeout -k 5 60 "$shadelab" bench "${@//\{\}/$k}" --out "$prefix$k" >>"$work/$name.out" 2>>"$work/$name.err" || rc=$?
        done
    fi
    if [ "$rc" -ne 0 ]; then fail "$name: the shards of bench $*: exit $rc: $(tail -3 "$work/$name.err")"; else pass; fi
    for k in 1 2 3; do
        grep -q "wrote [0-9]* files into $prefix$k; shard $k/3: the charts and the report come from the merge" "$work/$name.out" \
            && pass || fail "$name: shard $k/3 does not say it wrote $prefix$k and that the charts come from the merge: $(cat "$work/$name.out")"
        [ -f "$prefix$k/bench.json" ] && [ -f "$prefix$k/bench.csv" ] && [ ! -e "$prefix$k/pareto.png" ] && pass \
            || fail "$name: shard $k/3 wrote $(ls -A "$prefix$k" 2>/dev/null | tr '\n' ' '), expected bench.json and bench.csv and no charts"
    done
}
# partition NAME PREFIX SPLIT: each shard PREFIXk is whole groups of its own record, of SPLIT; no
# group in two shards; together the reference's groups.
partition() {
    local name=$1 prefix=$2 split=$3 k
    : >"$work/$name.groups"
    for k in 1 2 3; do
        check "$name" "shard $k/3 ($prefix$k/bench.json)" whole "$prefix$k" "$k/3" "$split"
        python3 "$q" groups "$prefix$k" >>"$work/$name.groups" 2>&1
    done
    [ -z "$(sort "$work/$name.groups" | uniq -d)" ] && pass \
        || fail "$name: a group in two shards: $(sort "$work/$name.groups" | uniq -d | tr '\n' ' ')"
    diff <(sort "$work/$name.groups") <(sort "$work/ref.groups") >/dev/null && pass \
        || fail "$name: the shards' groups ($(sort "$work/$name.groups" | tr '\n' ' ')) are not the matrix's ($(sort "$work/ref.groups" | tr '\n' ' '))"
}

# --- the unsharded run: the reference -----------------------------------------------------------
sl ref -- bench "${M[@]}" --out "$work/ref"
expect_rc ref 0
check ref "the unsharded run" whole "$work/ref" 1/1 hash
python3 "$q" groups "$work/ref" >"$work/ref.groups" 2>&1
[ "$(wc -l <"$work/ref.groups")" -eq 6 ] && pass || fail "ref: $(wc -l <"$work/ref.groups") groups, expected 6: $(cat "$work/ref.groups")"

# --- three shards through GNU parallel, one exact-dir shared -------------------------------------
shards hash "$work/s" "${M[@]}" --shard '{}/3' --exact-dir "$work/shared"
partition hash "$work/s" hash
# One exact image per scene and size, each an exact image file.
[ "$(ls -A "$work/shared" 2>/dev/null | tr '\n' ' ')" = "plane-64x48.exact sphere-64x48.exact " ] && pass \
    || fail "shared exact-dir holds $(ls -A "$work/shared" 2>/dev/null | tr '\n' ' '), expected plane-64x48.exact and sphere-64x48.exact"
for f in "$work"/shared/*.exact; do
    [ "$(head -1 "$f")" = "shadelab exact image 1" ] && pass || fail "$f does not start with the magic line: $(head -c 40 "$f")"
done
cp -r "$work/shared" "$work/shared.before"
# A fourth run, shard 1 again into another folder: the same groups, every exact image read (0 s),
# the same accuracy, and the shared files untouched.
sl read -- bench "${M[@]}" --shard 1/3 --exact-dir "$work/shared" --out "$work/s1-read"
expect_rc read 0
check read "shard 1/3 rerun" whole "$work/s1-read" 1/3 hash
[ "$(python3 "$q" groups "$work/s1-read")" = "$(python3 "$q" groups "$work/s1")" ] && pass \
    || fail "read: shard 1/3 rerun holds groups $(python3 "$q" groups "$work/s1-read" | tr '\n' ' '), the first time $(python3 "$q" groups "$work/s1" | tr '\n' ' ')"
check read "shard 1/3 rerun with the exact images there" read "$work/s1-read"
check read "shard 1/3 rerun against shard 1/3" same-rows "$work/s1-read" "$work/s1"
diff -r "$work/shared" "$work/shared.before" >/dev/null && pass || fail "read: a run reading the exact-dir changed it"

# --- the merge, in two orders ------------------------------------------------------------------
sl merge -- bench --merge "$work/s3" "$work/s1" "$work/s2" --out "$work/merged" --markdown "$work/merged.md"
expect_rc merge 0
grep -q "^3 shards, 60 cells: wrote $work/merged " "$work/merge.out" && pass || fail "merge: summary line: $(cat "$work/merge.out")"
for f in bench.json bench.csv; do [ -s "$work/merged/$f" ] && pass || fail "merge: no $f"; done
for f in pareto backends perspective; do is_png "$work/merged/$f.png" && pass || fail "merge: $f.png is not a PNG"; done
[ -s "$work/merged.md" ] && pass || fail "merge: no report $work/merged.md"
# The contact sheet, from the renders the shards kept, and the report links it.
for k in 1 2 3; do
    ls "$work/s$k"/renders/sphere-*.png >/dev/null 2>&1 || [ "$(python3 "$q" groups "$work/s$k" | grep -c '^sphere:')" -eq 0 ] \
        && pass || fail "shard $k measured a sphere group but kept no renders/sphere-*.png"
done
[ "$(head -c 8 "$work/merged/contact-sheet.png" | od -An -tx1 | tr -d ' ')" = 89504e470d0a1a0a ] && pass \
    || fail "merge: no contact-sheet.png"
grep -qF '(merged/contact-sheet.png)' "$work/merged.md" && pass || fail "merge: the report does not link the contact sheet"
for f in sphere-64x48.png plane-64x48.png; do
    cmp -s "$work/merged/exact/$f" "$work/ref/exact/$f" && pass || fail "merge: exact/$f is not the unsharded run's"
done
check merge "merged against the unsharded run" same-rows "$work/merged" "$work/ref"
[ "$(python3 "$q" groups "$work/merged" | tr '\n' ' ')" = "$(for k in 1 2 3; do python3 "$q" groups "$work/s$k"; done | tr '\n' ' ')" ] \
    && pass || fail "merge: its shard records are not shards 1, 2, 3's groups in shard order"
check merge "bench.csv provenance" csv-provenance "$work/merged"
sl merge2 -- bench --merge "$work/s2" "$work/s1" "$work/s3" --out "$work/merged2"
expect_rc merge2 0
check merge2 "merged s2 s1 s3 against merged s3 s1 s2" same-but-provenance "$work/merged2" "$work/merged"
cmp -s "$work/merged2/bench.csv" "$work/merged/bench.csv" && pass || fail "merge2: bench.csv differs from the other order's"

# --- the report: the shard table, the shard column, frame times only within a shard -------------
check merge "merged.md" tables "$work/merged.md" "$work/merged"
sl from -- bench --from "$work/merged/bench.json" --markdown "$work/from.md"
expect_rc from 0
check from "--from merged: from.md" tables "$work/from.md" "$work/merged"
check from "--from merged: from.md (the shards as hashed)" gouraud "$work/from.md" "$work/merged"
check merge "merged.md (the shards as hashed)" gouraud "$work/merged.md" "$work/merged"
sl from-ref -- bench --from "$work/ref/bench.json" --markdown "$work/ref.md"
expect_rc from-ref 0
check from-ref "--from the unsharded run" tables "$work/ref.md" "$work/ref" unsharded
said=$(python3 "$q" gouraud "$work/ref.md" "$work/ref" 2>&1) && [ "$said" = "16:same 32:same" ] && pass \
    || fail "from-ref: the unsharded report's Gouraud reading: $said (expected frame times at 16 and 32 segments)"
# Which groups share a shard is the hash's business, so the controls are made: the merged
# bench.json with its shard records holding other groups (the rows stay), redrawn by --from.
# The matrix's accuracy is deterministic: Gouraud gets under Phong's 8 segments at 16 over the
# sphere and at 32 in the highlight. "together": the sphere's groups in one shard, both readings
# give frame times; "apart": sphere:8 alone, neither does; "mixed": 8 with 16, not with 32.
declare -A layout=([together]="sphere:8,sphere:16,sphere:32;plane:8,plane:16;plane:32"
                   [apart]="sphere:8,plane:8;sphere:16,sphere:32,plane:16;plane:32"
                   [mixed]="sphere:8,sphere:16,plane:8;sphere:32,plane:16;plane:32")
for case in "together:16:same 32:same" "apart:16:different 32:different" "mixed:16:same 32:different"; do
    name=${case%%:*}
    want=${case#*:}
    python3 "$q" relayout "$work/merged" "$work/$name" "${layout[$name]}" || fail "$name: could not write the relaid bench.json"
    sl "$name" -- bench --from "$work/$name/bench.json" --markdown "$work/$name.md"
    expect_rc "$name" 0
    check "$name" "$name.md's tables" tables "$work/$name.md" "$work/$name"
    said=$(python3 "$q" gouraud "$work/$name.md" "$work/$name" 2>&1) && [ "$said" = "$want" ] && pass \
        || fail "$name: Gouraud reading: $said (expected $want)"
done

# --- the cut by --durations -------------------------------------------------------------------------
shards durations "$work/d" "${M[@]}" --shard '{}/3' --durations "$work/ref/bench.json"
partition durations "$work/d" durations
sl dmerge -- bench --merge "$work/d2" "$work/d3" "$work/d1" --out "$work/dmerged"
expect_rc dmerge 0
check dmerge "merged durations shards against the unsharded run" same-rows "$work/dmerged" "$work/ref"
check dmerge "bench.csv provenance" csv-provenance "$work/dmerged"

# --- what --merge refuses: one line, exit 2, neither --out nor --markdown written ------------------
# refused NAME TEXT... -- SHARDS...: bench --merge SHARDS --out $work/no-NAME --markdown
# $work/no-NAME.md is refused saying every TEXT.
refused() {
    local name=$1 texts=()
    shift
    while [ "$1" != "--" ]; do texts+=("$1"); shift; done
    shift
    sl "$name" -- bench --merge "$@" --out "$work/no-$name" --markdown "$work/no-$name.md"
    expect_error "$name" "${texts[@]}"
    [ ! -e "$work/no-$name" ] && [ ! -e "$work/no-$name.md" ] && pass \
        || fail "$name: the refused merge wrote $(ls -d "$work/no-$name"* | tr '\n' ' ')"
}
s1=$work/s1/bench.json
s2=$work/s2/bench.json
refused missing "shadelab: " "shard 3/3 is missing" -- "$work/s1" "$work/s2"
refused twice "shadelab: " "$s2" "shard 2/3 is given twice" -- "$work/s1" "$work/s2" "$work/s2" "$work/s3"
python3 "$q" drop-row "$work/s2" "$work/cut" || fail "could not write the cut-short shard"
refused cut "$work/cut/bench.json" "shard 2/3 holds 19 rows where its groups have 20 cells (no row for " -- "$work/s1" "$work/cut" "$work/s3"
python3 "$q" frames "$work/s2" "$work/foreign" || fail "could not write the foreign shard"
refused foreign "$work/foreign/bench.json" "another matrix than" "(frames 2 against 5)" -- "$work/s1" "$work/foreign" "$work/s3"
mkdir -p "$work/truncated"
head -c 2000 "$s2" >"$work/truncated/bench.json"
refused truncated "$work/truncated/bench.json: not a bench.json" -- "$work/s1" "$work/truncated" "$work/s3"
refused unsharded "$work/ref/bench.json" "is shard 1/1, of another split than" -- "$work/s1" "$work/s2" "$work/ref" "$work/s3"
refused merged "$work/merged/bench.json" "is a merge of 3 shards already" -- "$work/merged" "$work/s2" "$work/s3"
# Shards cut differently: a shard 2/3 holding shard 1/3's groups and rows.
python3 "$q" as-shard-2 "$work/s1" "$work/overlap" || fail "could not write the overlapping shard"
refused overlap "group " "is in shard 1/3 and in shard 2/3" "shards cut differently" -- "$work/s1" "$work/overlap" "$work/s3"
refused frames "--merge: cannot be combined with --frames" -- "$work/s1" "$work/s2" "$work/s3" --frames 3
# Shards cut by hash and by durations, even where their groups happen to fit together.
python3 "$q" relabel-split "$work/s2" "$work/relabel" || fail "could not write the relabelled shard"
refused split "$work/relabel/bench.json" "shard 2/3 was cut by durations" "by hash" -- "$work/s1" "$work/relabel" "$work/s3"

# --- what --from, --shard and --durations refuse -----------------------------------------------------
sl from-shard -- bench --from "$s1" --markdown "$work/no-from.md"
expect_error from-shard "--from $s1: is shard 1/3 of a matrix" "merge the shards first"
[ ! -e "$work/no-from.md" ] && [ ! -e "$work/s1/pareto.png" ] && pass || fail "from-shard: the refused --from wrote its report or charts"
sl markdown -- bench "${M[@]}" --shard 1/3 --markdown "$work/no-markdown.md" --out "$work/no-markdown"
expect_error markdown "--markdown $work/no-markdown.md: shard 1/3 measures a part of the matrix"
sl durations-alone -- bench "${M[@]}" --durations "$work/ref/bench.json" --out "$work/no-durations"
expect_error durations-alone "--durations $work/ref/bench.json: cuts shards; give --shard K/N too"
sl k0 -- bench "${M[@]}" --shard 0/3 --out "$work/no-k0"
expect_error k0 "--shard '0/3'"
sl positional -- bench "$work/s1" --out "$work/no-positional"
expect_error positional "$work/s1: a shard to merge, without --merge"
for name in markdown durations-alone k0 positional; do
    [ ! -e "$work/no-$name" ] && pass || fail "$name: the refused run made its --out folder"
done
[ ! -e "$work/no-markdown.md" ] && pass || fail "markdown: the refused run wrote its report"

# --- what --exact-dir refuses ---------------------------------------------------------------------
# exact_refused NAME TEXT...: the last sl exited 2 with one stderr line holding every TEXT and
# nothing on stdout (the shared images are checked before the run says anything), and made no
# --out folder.
exact_refused() {
    local name=$1
    shift
    expect_error "$name" "$@"
    [ ! -e "$work/no-$name" ] && pass || fail "$name: the refused run made its --out folder"
}
# The control: the one-cell matrix reads an intact copy and measures.
cp -r "$work/shared.before" "$work/x-intact"
sl tiny -- bench "${TINY[@]}" --exact-dir "$work/x-intact" --out "$work/tiny"
expect_rc tiny 0
check tiny "the one-cell matrix on an intact exact-dir" read "$work/tiny"
sl samples -- bench "${TINY[@]}" --samples 2 --exact-dir "$work/x-intact" --out "$work/no-samples"
exact_refused samples "$work/x-intact/sphere-64x48.exact" "computed for samples 4, this run needs 2"
cmp -s "$work/x-intact/sphere-64x48.exact" "$work/shared.before/sphere-64x48.exact" && pass \
    || fail "samples: the refused run changed $work/x-intact/sphere-64x48.exact"
cp -r "$work/shared.before" "$work/x-cut"
head -c 20000 "$work/shared.before/sphere-64x48.exact" >"$work/x-cut/sphere-64x48.exact"
sl cut-exact -- bench "${TINY[@]}" --exact-dir "$work/x-cut" --out "$work/no-cut-exact"
exact_refused cut-exact "$work/x-cut/sphere-64x48.exact" "bytes of pixels where 64x48 needs"
cp -r "$work/shared.before" "$work/x-not"
echo "not an image" >"$work/x-not/sphere-64x48.exact"
sl not-exact -- bench "${TINY[@]}" --exact-dir "$work/x-not" --out "$work/no-not-exact"
exact_refused not-exact "$work/x-not/sphere-64x48.exact" "not an exact image file"

if [ "$failures" -eq 0 ]; then
    echo "bench shards: $passes checks passed"
else
    echo "bench shards: $passes checks passed, $failures FAILED"
fi
[ "$failures" -eq 0 ]
