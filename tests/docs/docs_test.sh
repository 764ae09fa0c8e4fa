#!/usr/bin/env bash
# The lists the build knows, held to the build (label cli): wherever a doc lists them by hand,
#  - the test labels: a table after a `<!-- labels -->` line lists exactly the labels of
#    `ctest --print-labels` in BUILD (a row naming `-DSHADELAB_X=ON` only when BUILD has it on),
#    and no other line lists five labels or more (point at docs/testing.md instead);
#  - the layers: DESIGN.md's `level N  parts` lines, DESIGN.md's table of parts, usage.md's
#    Layout and app/CMakeLists.txt's chain (its libraries) name exactly the parts of
#    tests/unit/layers_test.cpp's table, at its levels (the chain's lines together: a part at
#    its furthest position on any);
#  - the tables of contents: a doc over 250 lines links each of its ## headings, and every
#    link to a heading finds one;
#  - the command synopses of docs/usage.md (and the `shadelab ...` lines of auto.md, exact.md and
#    suite.md): each names a command `shadelab ... --help` knows, only options that help lists,
#    and the Usage line's required arguments; in usage.md every command has one.
# Each finding is one line: FILE:LINE: what differs. The negative controls: copies of the docs
# with one label, one layer and one option spoiled must fail the same checks.
# Usage: docs_test.sh SHADELAB SOURCE BUILD
set -uo pipefail
shadelab=$1
root=$2
build=$3
cd "$root" || exit 2
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
findings=0
report() {
    echo "docs: $*" >&2
    findings=$((findings + 1))
}

# --- labels ---------------------------------------------------------------------------------
mapfile -t labels < <(ctest --test-dir "$build" --print-labels 2>/dev/null | sed -n 's/^  \([^ ]\+\)$/\1/p')
[ ${#labels[@]} -ge 3 ] || { echo "docs: ctest --print-labels in $build gave ${#labels[@]} labels" >&2; exit 2; }
option_on() { grep -q "^$1:[A-Z]*=\(ON\|1\|TRUE\|YES\)$" "$build/CMakeCache.txt"; }
is_label() {
    local label
    for label in "${labels[@]}"; do [ "$label" = "$1" ] && return 0; done
    return 1
}

# The table after the marker: "LINE LABEL OPTION" per row (OPTION "-" when none).
label_rows() {
    awk '/^<!-- labels -->/ { on = 1; next }
         on && /^\|/ { if (match($0, /^\| `[^`]+`/)) {
                           label = substr($0, 4, RLENGTH - 4)
                           option = "-"
                           if (match($0, /-DSHADELAB_[A-Z_]+=ON/)) option = substr($0, RSTART + 2, RLENGTH - 5)
                           print NR, label, option } next }
         on { on = 0 }' "$1"
}

check_labels() { # DOC: its marked table against the build's labels
    local doc=$1 marker line label option listed=()
    marker=$(grep -n -m1 '^<!-- labels -->' "$doc" | cut -d: -f1)
    while read -r line label option; do
        listed+=("$label")
        if [ "$option" != - ] && ! option_on "$option"; then
            is_label "$label" && report "$doc:$line: label '$label' is listed as needing $option=ON, but $build has it without"
        elif ! is_label "$label"; then
            report "$doc:$line: label '$label' is listed, but no test of $build has it (ctest --print-labels)"
        fi
    done < <(label_rows "$doc")
    for label in "${labels[@]}"; do
        [[ " ${listed[*]} " == *" $label "* ]] || report "$doc:$marker: label '$label' (ctest --print-labels) is not in the table"
    done
}

check_no_hand_lists() { # DOC: no unmarked line names five labels or more
    local doc=$1 number count
    while read -r number count; do
        report "$doc:$number: lists $count labels by hand; point at docs/testing.md's table instead"
    done < <(awk -v labels="${labels[*]}" 'BEGIN { n = split(labels, label, " ") }
        /^\|/ { next }
        { count = 0; for (i = 1; i <= n; i++) if (index($0, "`" label[i] "`")) count++
          if (count >= 5) print NR, count }' "$doc")
}

# --- layers ---------------------------------------------------------------------------------
# "PART LEVEL", sorted, from the `levels = { {"core", 0}, ... };` table.
layers_table() {
    sed -n '/levels = {/,/};/p' tests/unit/layers_test.cpp | grep -o '{"[a-z_]*", *[0-9]*}' \
        | sed 's/{"\([a-z_]*\)", *\([0-9]*\)}/\1 \2/' | sort
}
layers_table > "$scratch/layers"
[ "$(wc -l < "$scratch/layers")" -ge 5 ] || { echo "docs: no layer table read from tests/unit/layers_test.cpp" >&2; exit 2; }
# The parts that are libraries (app/CMakeLists.txt's add_library(shadelab_PART ...)).
while read -r part level; do
    grep -q "^add_library(shadelab_$part " app/CMakeLists.txt && echo "$part $level"
done < "$scratch/layers" > "$scratch/library-layers"

compare_layers() { # WHERE EXPECTED FOUND: one line per part that differs
    local where=$1 part level
    while read -r part level; do
        grep -q "^$part " "$3" || report "$where: part '$part' (level $level in tests/unit/layers_test.cpp) is missing"
    done < "$2"
    while read -r part level; do
        grep -qx "$part $level" "$2" && continue
        if grep -q "^$part " "$2"; then
            report "$where: part '$part' is at level $level; tests/unit/layers_test.cpp says $(grep "^$part " "$2" | cut -d' ' -f2)"
        else
            report "$where: part '$part' is not in tests/unit/layers_test.cpp's table"
        fi
    done < "$3"
}

check_design_levels() { # DESIGN.md: the lines "level N  part, part   libraries"
    local doc=$1 first
    first=$(grep -n -m1 '^level [0-9]' "$doc" | cut -d: -f1)
    [ -n "$first" ] || { report "$doc:1: no 'level N  parts' lines"; return; }
    sed -n 's/^level \([0-9]*\)  *\([a-z_]*\(, [a-z_]*\)*\).*/\1 \2/p' "$doc" \
        | awk '{ for (i = 2; i <= NF; i++) { sub(/,$/, "", $i); print $i, $1 } }' | sort > "$scratch/found"
    compare_layers "$doc:$first" "$scratch/layers" "$scratch/found"
}

# The parts a list names ($3, one a line) against layers_test.cpp's, each difference reported
# at $1 ("FILE:LINE") with $2's wording of where a part is listed ("a row", "an app/PART/ line").
report_part_differences() {
    local where=$1 listing=$2 found=$3
    cut -d' ' -f1 "$scratch/layers" | sort > "$scratch/parts"
    diff "$scratch/parts" "$found" | sed -n 's/^\([<>]\) //p' > "$scratch/parts-diff" || true
    while read -r part; do
        if grep -qx "$part" "$scratch/parts"; then
            report "$where: part '$part' (tests/unit/layers_test.cpp) has no $listing"
        else
            report "$where: $listing names '$part', which tests/unit/layers_test.cpp does not"
        fi
    done < "$scratch/parts-diff"
}

check_design_parts() { # DESIGN.md: the table's rows "| part | `app/part/` ..."
    local doc=$1 first
    first=$(grep -n -m1 '^| [a-z_]* | `app/' "$doc" | cut -d: -f1)
    [ -n "$first" ] || { report "$doc:1: no table of parts"; return; }
    sed -n 's/^| \([a-z_]*\) | `app\/.*/\1/p' "$doc" | sort > "$scratch/found-parts"
    report_part_differences "$doc:$first" "row in the table of parts" "$scratch/found-parts"
}

check_layout() { # usage.md's Layout: the app/PART/ lines
    local doc=$1 first
    first=$(grep -n -m1 '^app/[a-z_]*/ ' "$doc" | cut -d: -f1)
    [ -n "$first" ] || { report "$doc:1: no Layout of app/'s folders"; return; }
    sed -n 's/^app\/\([a-z_]*\)\/ .*/\1/p' "$doc" | sort > "$scratch/found-folders"
    report_part_differences "$doc:$first" "app/PART/ line in the Layout" "$scratch/found-folders"
}

check_chain() { # app/CMakeLists.txt: "#   core <- scene <- {gpu, ref, compare} <- ..." lines
    local file=$1 line
    line=$(grep -n -m1 '^#   core <-' "$file" | cut -d: -f1)
    [ -n "$line" ] || { report "$file:1: no '#   core <- ...' chain"; return; }
    # Every chain line counts (a second one, "core <- plot <- bench", names a side branch): a
    # part's level is its furthest position on any of them, its longest way down to core.
    grep '^#   core <-' "$file" | sed 's/^#   //' | awk -F' <- ' '{ for (i = 1; i <= NF; i++) {
        gsub(/[{}]/, "", $i); n = split($i, parts, ", ")
        for (j = 1; j <= n; j++) if (!(parts[j] in at) || at[parts[j]] < i - 1) at[parts[j]] = i - 1 } }
        END { for (part in at) print part, at[part] }' \
        | sort > "$scratch/found"
    # The chain's positions count library levels: renumber the table's the same way.
    awk '{ print $2 }' "$scratch/library-layers" | sort -un | awk '{ print $1, NR - 1 }' > "$scratch/renumber"
    awk 'NR == FNR { to[$1] = $2; next } { print $1, to[$2] }' "$scratch/renumber" "$scratch/library-layers" \
        | sort > "$scratch/expected-chain"
    compare_layers "$file:$line" "$scratch/expected-chain" "$scratch/found"
}

# --- synopses -------------------------------------------------------------------------------
# "LINE TEXT" per synopsis of DOC's code blocks: a line "shadelab ..." (its description cut at
# two spaces) with the lines "  [...]" that continue it.
synopses() {
    awk '/^```/ { block = !block; if (at) print at, text; at = 0; next }
         !block { next }
         /^shadelab / { if (at) print at, text; at = NR; text = $0; sub(/  +[^ ].*$/, "", text); next }
         at && /^  / { text = text $0; next }
         { if (at) print at, text; at = 0 }
         END { if (at) print at, text }' "$1"
}

declare -A helps # a command path's --help: learn it (in this shell), then read it
learn() {
    local key="${*:-.}"
    [ -n "${helps[$key]+set}" ] || helps[$key]=$("$shadelab" "$@" --help 2>/dev/null)
}
help_of() { printf '%s\n' "${helps[${*:-.}]}"; }
usage_line() { # PATH...: its Usage line into $usage
    local line
    usage=
    while IFS= read -r line; do [[ $line == "Usage: "* ]] && { usage=$line; return; }; done <<<"${helps[${*:-.}]}"
}

check_synopses() { # DOC [complete]: complete, every command must have a synopsis there
    local doc=$1 line text words path usage help word option argument rest seen=" "
    while read -r line text; do
        read -ra words <<<"$text"
        path=()
        for word in "${words[@]:1}"; do
            [[ $word =~ ^[a-z]+$ ]] || break
            learn "${path[@]}" "$word"
            usage_line "${path[@]}" "$word"
            [[ $usage == "Usage: shadelab ${path[*]:+${path[*]} }$word "* ]] || break
            path+=("$word")
        done
        [ ${#path[@]} -eq 0 ] && [[ $text == "shadelab COMMAND "* ]] && continue
        learn "${path[@]}"
        usage_line "${path[@]}"
        help=${helps[${path[*]:-.}]}
        seen+="${path[*]}|"
        rest=" $text"
        while [[ $rest =~ [[\ ](--?[a-zA-Z][a-zA-Z-]*)(.*) ]]; do
            option=${BASH_REMATCH[1]}
            rest=${BASH_REMATCH[2]}
            [[ $help =~ (^|[ ,])$option([ ,]|$'\n') ]] || report "$doc:$line: 'shadelab ${path[*]}': $option is not in its --help ($usage)"
        done
        # The Usage line's required arguments (after [OPTIONS], not bracketed) appear.
        for argument in ${usage#*\[OPTIONS\]}; do
            [[ $argument == \[* || $argument == SUBCOMMAND ]] && continue
            argument=${argument%...}
            [[ " $text " =~ \ $argument(\.\.\.|\.[a-z]+)?\  ]] || report "$doc:$line: 'shadelab ${path[*]}' takes $argument ($usage), which the synopsis leaves out"
        done
    done < <(synopses "$doc")
    [ "${2:-}" = complete ] || return 0
    # Every command (and every command's command) has a synopsis.
    local command sub
    learn
    for command in $(help_of | sed -n '/^Subcommands:/,/^$/s/^  \([a-z]*\) .*/\1/p'); do
        learn "$command"
        if [[ $(help_of "$command") == *$'\nSubcommands:'* ]]; then
            for sub in $(help_of "$command" | sed -n '/^Subcommands:/,/^$/s/^  \([a-z]*\) .*/\1/p'); do
                [[ $seen == *" $command $sub|"* || $seen == *"|$command $sub|"* ]] \
                    || report "$doc:1: 'shadelab $command $sub' has no synopsis"
            done
        else
            [[ $seen == *" $command|"* || $seen == *"|$command|"* ]] || report "$doc:1: 'shadelab $command' has no synopsis"
        fi
    done
}

# --- tables of contents ---------------------------------------------------------------------
# A doc over 250 lines (not a generated one) links each of its ## headings; every link to an
# anchor of its own (#...) finds a heading there. Anchors as GitHub makes them: lower case,
# punctuation but - and _ dropped, spaces as -, a repeated one numbered -1, -2, ...
check_anchors() { # DOC
    local doc=$1 number message
    while read -r number message; do
        report "$doc:$number: $message"
    done < <(awk -v long="$(($(wc -l < "$1") > 250))" '
        function anchor(text,   a) { a = tolower(text); gsub(/[^a-z0-9 _-]/, "", a); gsub(/ /, "-", a); return a }
        /^```/ { code = !code; next }
        code { next }
        /^<!-- Generated by/ { long = 0 }
        /^#+ / { text = $0; sub(/^#+ /, "", text); a = anchor(text)
                 if (a in seen) { seen[a]++; a = a "-" seen[a] - 1 } else seen[a] = 1
                 anchors[a] = 1; if ($0 ~ /^## /) { second[a] = NR; title[a] = text } }
        { line = $0
          while (match(line, /\]\(#[^)]*\)/)) { target = substr(line, RSTART + 3, RLENGTH - 4)
                 links[target] = links[target] ? links[target] : NR; line = substr(line, RSTART + RLENGTH) } }
        END { for (t in links) if (!(t in anchors)) print links[t], "the link #" t " finds no heading"
              if (long) for (a in second) if (!(a in links))
                  print second[a], "the contents do not link \"## " title[a] "\" (#" a ")" }' "$1" | sort -n)
}

# --- the checks, each first on a spoiled copy that must fail it -----------------------------
expect_failure() { # WHAT COMMAND...: the check must report something
    local before=$findings
    "${@:2}" 2>/dev/null
    if [ $findings -eq $before ]; then
        echo "docs: negative control: $1 was not found: the check cannot fail" >&2
        exit 1
    fi
    findings=$before
}
label_doc=$(grep -l '^<!-- labels -->' docs/*.md README.md | head -1)
[ -n "$label_doc" ] || { echo "docs: no doc holds a '<!-- labels -->' table" >&2; exit 1; }
grep -v "^| \`${labels[0]}\`" "$label_doc" > "$scratch/no-label.md"
expect_failure "$label_doc without label '${labels[0]}'" check_labels "$scratch/no-label.md"
sed 's/^level 0  core /level 0  core, nowhere /' docs/DESIGN.md > "$scratch/extra-layer.md"
expect_failure "DESIGN.md with a layer 'nowhere'" check_design_levels "$scratch/extra-layer.md"
sed '0,/^#   core <-/s/^#   core <-/#   core <- nowhere <-/' app/CMakeLists.txt > "$scratch/extra-chain.txt"
expect_failure "app/CMakeLists.txt's chain with a level 'nowhere'" check_chain "$scratch/extra-chain.txt"
sed '0,/^shadelab render /s/^shadelab render /shadelab render --no-such-option /' docs/usage.md > "$scratch/bad-option.md"
expect_failure "usage.md with --no-such-option" check_synopses "$scratch/bad-option.md" complete

sed '/^- \[Conventions\]/d' docs/DESIGN.md > "$scratch/no-contents-line.md"
expect_failure "DESIGN.md's contents without Conventions" check_anchors "$scratch/no-contents-line.md"

for doc in docs/*.md README.md; do
    check_anchors "$doc"
    if grep -q '^<!-- labels -->' "$doc"; then check_labels "$doc"; fi
    check_no_hand_lists "$doc"
done
check_design_levels docs/DESIGN.md
check_design_parts docs/DESIGN.md
check_layout docs/usage.md
check_chain app/CMakeLists.txt
check_synopses docs/usage.md complete
for doc in docs/auto.md docs/exact.md docs/suite.md; do check_synopses "$doc"; done

if [ $findings -gt 0 ]; then
    echo "docs: $findings difference(s) between the docs and the build" >&2
    exit 1
fi
echo "docs: labels (${#labels[@]}), layers ($(wc -l < "$scratch/layers") parts), the tables of contents and the synopses agree with the build"
