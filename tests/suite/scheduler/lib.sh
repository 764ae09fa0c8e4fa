# Shared by tests/suite/scheduler/*_test.sh (sourced): the recipes read out of docs/suite.md, so
# that what runs is what the doc shows, and a checkout of the files the shipped suite reads.
# The sourcing script sets $shadelab, $source_dir and $work first.
# shellcheck shell=bash
# shellcheck source=../lib.sh
source "$(dirname "${BASH_SOURCE[0]}")/../lib.sh"

# recipe HEADING N: the Nth fenced block (from 1) under the docs/suite.md heading line HEADING,
# before the next heading; exit 2, with a line on stderr, when there is none.
recipe() {
    awk -v heading="$1" -v n="$2" '
        !fenced && /^#+ / { within = ($0 == heading); next }
        within && /^```/ { if (fenced) { fenced = 0; if (block == n) done = 1; next }
                           fenced = 1; block++; next }
        within && fenced && block == n { print; found = 1 }
        END { exit(found && done ? 0 : 2) }' "$source_dir/docs/suite.md" \
        || { echo "docs/suite.md: no block $2 under '$1'" >&2; return 2; }
}

# checkout DIR: what a checkout holds for the shipped suite's run, copied from the source: the
# suite and the assets its first [[models]] names (the other models are Debian's or procedural).
checkout() {
    mkdir -p "$1/tests/suite"
    cp "$source_dir/tests/suite/shipped.toml" "$1/tests/suite/"
    cp -r "$source_dir/assets" "$1/"
}

# same_statuses NAME MERGED BASE [CRASHED]: the "case,status" lines of the merged results.csv
# are the unsharded run's (its 132 cases), with CRASHED's status crash when given.
same_statuses() {
    local want=$work/$1.base-statuses got=$work/$1.statuses
    csvq "$2" status >"$got" || true
    csvq "$3" status | sed "s|^${4:-<none>},.*|${4-},crash|" >"$want" || true
    if [ "$(wc -l <"$want")" -eq 132 ] && cmp -s "$want" "$got"; then
        pass
    else
        fail "$1: (case,status) are not the unsharded run's${4:+ with $4 crashed}:" \
            "$(diff "$want" "$got" | head -5 | tr '\n' ' ')"
    fi
}
# expect NAME WANT GOT WHAT: pass when GOT is WANT, or name the check.
expect() {
    if [ "$3" = "$2" ]; then pass; else fail "$1: $4 '$3', expected '$2'"; fi
}
