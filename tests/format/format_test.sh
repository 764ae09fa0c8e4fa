#!/usr/bin/env bash
# The C++ of app/ and tests/ as Debian 12's clang-format 14 writes it under .clang-format
# (label format). Another clang-format writes other bytes, so the check is pinned to 14 and
# refuses to judge with any other. Reformat with: clang-format-14 -i FILE...
# The negative control: a copy of a source file with one line spoiled must fail the same check.
set -euo pipefail
root=$1
formatter=${CLANG_FORMAT:-clang-format-14}
command -v "$formatter" >/dev/null || { echo "format: $formatter not found (cmake/setup.sh installs clang-format-14)" >&2; exit 1; }
version=$("$formatter" --version)
[[ $version == *"version 14."* ]] || { echo "format: $formatter is '$version', the check is pinned to 14" >&2; exit 1; }

cd "$root"
mapfile -d '' files < <(find app tests -type f \( -name '*.cpp' -o -name '*.h' \) -print0 | sort -z)
[ ${#files[@]} -gt 100 ] || { echo "format: only ${#files[@]} C++ files under app/ and tests/" >&2; exit 1; }

scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
# The control first: the check must see a spoiled copy (an indented include, a long line).
cp .clang-format "$scratch/"
{ echo '   #include <vector>'; cat app/core/statistics.cpp; } > "$scratch/spoiled.cpp"
if "$formatter" --dry-run -Werror "$scratch/spoiled.cpp" 2>/dev/null; then
    echo "format: the negative control passed: the check cannot fail" >&2
    exit 1
fi

# One run over every file; each finding names its file ("FILE:LINE:COL: error: ...").
if ! report=$("$formatter" --dry-run -Werror "${files[@]}" 2>&1); then
    mapfile -t bad < <(grep -o '^[^:]*:[0-9]*:[0-9]*: error' <<<"$report" | cut -d: -f1 | sort -u)
    echo "format: ${#bad[@]} of ${#files[@]} files differ from $formatter's output (clang-format-14 -i FILE):" >&2
    printf '  %s\n' "${bad[@]}" >&2
    exit 1
fi
echo "format: ${#files[@]} files as clang-format 14 writes them"
