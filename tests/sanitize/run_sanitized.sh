#!/usr/bin/env bash
# The unit, corpus and extremes tests again, in a build with AddressSanitizer and
# UndefinedBehaviorSanitizer (-DSHADELAB_SANITIZE=ON) in a folder of its own. Any sanitizer
# report fails the test that caused it. Leaks inside the libraries shadelab uses are
# suppressed by tests/sanitize/lsan.supp, each with its reason (and see below for Mesa).
# Usage: run_sanitized.sh SOURCE_DIR BUILD_DIR
set -euo pipefail
source_dir=$(cd "$1" && pwd)
build_dir=$2
cmake -S "$source_dir" -B "$build_dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSHADELAB_SANITIZE=ON >/dev/null
# Only what the three labels run: the binary (corpus) and the unit and extremes tests.
cmake --build "$build_dir" --parallel 2 --target shadelab shadelab_unit_tests shadelab_ref_tests \
    shadelab_extremes_tests >/dev/null
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
export LSAN_OPTIONS="suppressions=$source_dir/tests/sanitize/lsan.supp:print_suppressions=0"
# Without GL: every sanitizer, leaks included.
ASAN_OPTIONS="detect_leaks=1:halt_on_error=1" \
    ctest --test-dir "$build_dir" -L '^unit$' --output-on-failure -j2
# With GL (EGL, OSMesa): Mesa's EGL and llvmpipe keep a few allocations to the end, reached
# through JIT-compiled code and frames without frame pointers, so LeakSanitizer can neither
# symbolise nor suppress them by name. Those processes are checked for memory errors and
# undefined behaviour, not for leaks.
ASAN_OPTIONS="detect_leaks=0:halt_on_error=1" \
    ctest --test-dir "$build_dir" -L '^(corpus|extremes)$' --output-on-failure -j2
