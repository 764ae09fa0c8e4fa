# Shared by tests/suite/suite_test.sh, shard_test.sh, hostile_test.sh, tests/bench/shard_test.sh
# and tests/memory/scaling_test.sh (sourced): the harness's counters (tests/support/harness.sh),
# shadelab under a watchdog, the one-line-error rule, and results.csv read through python's csv
# module. The sourcing script sets $shadelab and $work first.
# shellcheck shell=bash
# shellcheck source-path=SCRIPTDIR source=../support/harness.sh
source "$(dirname "${BASH_SOURCE[0]}")/../support/harness.sh"

# sl NAME [VAR=VALUE...] -- ARGS...: shadelab ARGS under a minute's watchdog (many times what a
# small suite or a shard of the shipped one takes: past it shadelab hangs, 124/137), with
# VAR=VALUE in its environment; stdout in $work/NAME.out, stderr in $work/NAME.err, the exit
# code in $rc.
rc=0
sl() {
    local name=$1
    shift
    local vars=()
    while [ "$1" != "--" ]; do vars+=("$1"); shift; done
    shift
    rm -rf "$work/tsv"
    timeout -k 5 60 env "${vars[@]}" "$shadelab" "$@" >"$work/$name.out" 2>"$work/$name.err"
    rc=$?
    if [ "$rc" -eq 124 ] || [ "$rc" -eq 137 ]; then fail "$name: shadelab $*: hung (killed after 60 s)"; fi
}
# expect_rc NAME CODE: the last sl call exited with CODE.
expect_rc() {
    if [ "$rc" -eq "$2" ]; then pass; else fail "$1: exit $rc, expected $2: $(tail -3 "$work/$1.err")"; fi
}
# expect_error NAME TEXT...: the last sl call exited 2 with one stderr line holding every TEXT and
# nothing on stdout.
expect_error() {
    local name=$1
    shift
    local lines text
    lines=$(wc -l <"$work/$name.err")
    if [ "$rc" -ne 2 ]; then fail "$name: exit $rc, expected 2 ($(cat "$work/$name.err"))"; return; fi
    if [ "$lines" -ne 1 ]; then fail "$name: $lines stderr lines, expected 1: $(cat "$work/$name.err")"; return; fi
    for text in "$@"; do
        grep -qF -- "$text" "$work/$name.err" || { fail "$name: stderr does not mention '$text': $(cat "$work/$name.err")"; return; }
    done
    if [ -s "$work/$name.out" ]; then fail "$name: wrote to stdout on error: $(cat "$work/$name.out")"; return; fi
    pass
}

is_png() { [ -f "$1" ] && [ "$(head -c 8 "$1" | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ]; }

# results.csv holds provenance fields with commas and quotes: python's csv module reads it, once
# per file (a python start is a tenth of a second or more here), into a tab-separated copy that
# awk answers from. csvq FILE COLUMN: "case,VALUE" per row, in file order; csvq FILE COLUMN CASE:
# that case's VALUE. sl drops the copies, since a run may rewrite the files.
csvq() {
    local file=$1 column=$2 name=${3-} copy
    copy=$work/tsv/$(printf %s "$file" | tr / _)
    if [ ! -f "$copy" ]; then
        mkdir -p "$work/tsv"
        python3 -c '
import csv, sys
for row in csv.reader(open(sys.argv[1], newline="")):
    print("\t".join(v.replace("\t", " ").replace("\n", " ") for v in row))' "$file" >"$copy" 2>/dev/null \
            || { rm -f "$copy"; echo "<no $file>"; return 1; }
    fi
    awk -F '\t' -v column="$column" -v name="$name" '
        NR == 1 { for (i = 1; i <= NF; ++i) if ($i == column) c = i; next }
        name == "" { print $1 "," $c; next }
        $1 == name { found++; value = $c }
        END { if (name != "") print (found == 1 ? value : "<" found + 0 " rows of " name ">") }' "$copy"
}
rows() { # rows FILE: how many cases a results.csv or failures.csv holds
    local list
    list=$(csvq "$1" case) || { echo none; return; }
    if [ -z "$list" ]; then echo 0; else printf '%s\n' "$list" | wc -l; fi
}

# write_small FILE: the small suite both tests write (procedural scenes at 64x48, a few ms a
# case). small.toml: 9 cases, nothing failing (plane:8 warns: one step over 0.5/255 on many pixels).
# The models are named, so that case names do not hang on how a procedural spec becomes a name.
# sphere/phong/egl/64x48/default (sphere:16) differs from the reference by one step somewhere,
# so strict.toml, the same cases with impossible thresholds on the sphere, fails exactly there.
write_small() { # write_small FILE [SPHERE_SETTINGS]
    cat >"$1" <<EOF
name = "small"
[defaults]
modes = ["flat", "gouraud", "phong"]
backends = ["egl"]
against = "cpu"
sizes = ["64x48"]
cameras = ["default"]
[[models]]
procedural = "sphere:16"
name = "sphere"
${2-}
[[models]]
procedural = "torus:24"
name = "torus"
[[models]]
procedural = "plane:8"
name = "plane"
EOF
}

# find_parallel: GNU parallel (cmake/debian-packages.txt) runs the shards, as a CI job on one
# machine would, with a HOME of its own (it keeps its state and the citation notice's in
# ~/.parallel): have_parallel=1. Without it, a FAIL and have_parallel=0, so that a test runs its
# shards one after another and its other checks still run.
find_parallel() {
    mkdir -p "$work/home/.parallel"
    touch "$work/home/.parallel/will-cite"
    if HOME=$work/home parallel --will-cite --version 2>/dev/null | grep -q '^GNU parallel'; then
        pass
        have_parallel=1
    else
        fail "GNU parallel: 'parallel --version' does not say GNU parallel (not installed? cmake/debian-packages.txt)"
        have_parallel=0
    fi
}
