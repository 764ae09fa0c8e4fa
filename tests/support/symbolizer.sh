# Sourced by the sanitizer scripts (tests/fuzz, tests/sanitize). LeakSanitizer's suppressions
# name functions, and a stack that cannot be symbolised has no function names: every
# suppression then matches nothing, and a leak inside a library fails the run with frames
# that say nothing. So the symboliser is not left to chance: require_symbolizer BINARY FUNCTION
# points ASAN_SYMBOLIZER_PATH at the llvm-symbolizer that cmake/debian-packages.txt installs
# (package llvm-14) and fails, loudly, unless it turns the address of FUNCTION in BINARY back
# into that name.
require_symbolizer() {
    local binary=$1 function=$2 symbolizer address answer
    symbolizer=$(command -v llvm-symbolizer-14 || command -v llvm-symbolizer || true)
    if [ -z "$symbolizer" ]; then
        echo "FAIL: llvm-symbolizer is not installed (package llvm-14, cmake/debian-packages.txt):" \
             "sanitizer stacks could not be symbolised and the suppressions would match nothing" >&2
        return 1
    fi
    # nm into a variable first: awk's early exit would end nm with SIGPIPE under pipefail.
    local symbols
    symbols=$(nm --defined-only "$binary")
    address=$(awk -v f="$function" '$3 == f && !found {print "0x" $1; found = 1}' <<<"$symbols")
    if [ -z "$address" ]; then
        echo "FAIL: $binary has no symbol $function to check the symboliser with" >&2
        return 1
    fi
    answer=$("$symbolizer" --obj="$binary" "$address" 2>&1 | head -1 || true)
    if [ "$answer" != "$function" ]; then
        echo "FAIL: $symbolizer cannot symbolise $binary ($address gave '$answer', not $function):" \
             "sanitizer stacks would have no function names and the suppressions would match nothing" >&2
        return 1
    fi
    export ASAN_SYMBOLIZER_PATH=$symbolizer
    echo "symbolizer: $symbolizer (checked on $function in $(basename "$binary"))"
}
