#!/usr/bin/env bash
# The unit, corpus, extremes and shipped-suite tests again, in a build with AddressSanitizer and
# UndefinedBehaviorSanitizer (-DSHADELAB_SANITIZE=ON) in a folder of its own, leak checks on
# everywhere. Any sanitizer report fails the run. Leaks inside the libraries shadelab uses are
# suppressed by tests/sanitize/lsan.supp, each with its reason.
# Usage: run_sanitized.sh SOURCE_DIR BUILD_DIR
set -euo pipefail
# set -e alone ends the script without a word; say which command stopped it.
trap 'echo "sanitize: stopped at line $LINENO by: $BASH_COMMAND (exit $?)" >&2' ERR
source_dir=$(cd "$1" && pwd)
build_dir=$2
# -O1 -g1 instead of RelWithDebInfo's -O2 -g: half the compile time (ref/reference_renderer.cpp:
# 7 s against 15 s), reports still name file and line, and -O1 is what ASan's documentation
# recommends. NDEBUG as in the other builds, so the same code is checked. At -O1 GCC 12 warns
# maybe-uninitialized inside libstdc++'s <regex> (std::function moves), a false positive that
# buried the real error in CI's log: off for this build only.
cmake -S "$source_dir" -B "$build_dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSHADELAB_SANITIZE=ON \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG -Wno-maybe-uninitialized" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" \
    >/dev/null
# Only what the three labels run: the binary (corpus), the unit tests (a binary per part,
# shadelab_unit_test_binaries) and the extremes tests.
cmake --build "$build_dir" --parallel 2 --target shadelab shadelab_unit_test_binaries shadelab_extremes_tests >/dev/null
# Reports with function names, or no run at all (the suppressions match function names).
# shellcheck source=../support/symbolizer.sh
source "$source_dir/tests/support/symbolizer.sh"
require_symbolizer "$build_dir/shadelab" main
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
export LSAN_OPTIONS="suppressions=$source_dir/tests/sanitize/lsan.supp:print_suppressions=0"
export ASAN_OPTIONS="detect_leaks=1:halt_on_error=1"

# Leak checks with GL. Mesa's EGL dlcloses its DRI driver in eglTerminate; what the driver's
# globals pointed to then looks leaked, from frames in a module that is gone (reported as
# "<unknown module>" or as whatever library lies below it, which changes with ASLR, so no
# suppression can name it). Preloading the driver keeps it mapped, and LeakSanitizer finds
# those blocks reachable from its globals, which they are. ASan's runtime must come first.
# awk reads all of ldd's output: an early exit would end ldd with SIGPIPE, which pipefail and
# set -e turn into a silent failure of the whole script (it did, in CI, on a busy machine).
asan_runtime=$(ldd "$build_dir/shadelab" | awk '/libasan/ && !found {print $3; found = 1}')
dri_driver=$(EGL_LOG_LEVEL=debug ASAN_OPTIONS=detect_leaks=0 "$build_dir/shadelab" render --size 1x1 \
    -o "$build_dir/driver-probe.png" 2>&1 | sed -n 's/.*MESA-LOADER: dlopen(\(.*\))$/\1/p' | tail -1 || true)
gl_preload="" gl_leaks=0
if [ -n "$asan_runtime" ] && [ -f "$dri_driver" ]; then
    gl_preload="$asan_runtime:$dri_driver" gl_leaks=1
else
    echo "sanitize: no DRI driver found in EGL's log: GL processes run without leak checks"
fi
# The shadelab binary as the corpus runs it: the preload for shadelab only, not for the
# script's own tools.
wrapper="$build_dir/shadelab-sanitized"
printf '#!/bin/sh\nLD_PRELOAD="%s" ASAN_OPTIONS="detect_leaks=%s:halt_on_error=1" exec "%s" "$@"\n' \
    "$gl_preload" "$gl_leaks" "$(cd "$build_dir" && pwd)/shadelab" >"$wrapper"
chmod +x "$wrapper"

failed=0
# The corpus (46 shadelab processes, one after another) beside the unit tests.
bash "$source_dir/tests/corpus/corpus_test.sh" "$wrapper" >"$build_dir/corpus.log" 2>&1 &
corpus=$!
ctest --test-dir "$build_dir" -L '^unit$' --output-on-failure -j2 || failed=1
# The extremes suite in one process rather than ctest's one per test: every case, mode and
# backend, without paying ASan's and Mesa's start-up 111 times (9 s; ctest's 111 processes took
# most of the 195 s that corpus and extremes took together). A report stops the run; gtest's
# "[ RUN ]" line above it names the case.
LD_PRELOAD="$gl_preload" ASAN_OPTIONS="detect_leaks=$gl_leaks:halt_on_error=1" \
    "$build_dir/tests/shadelab_extremes_tests" >"$build_dir/extremes.log" 2>&1 || {
    tail -60 "$build_dir/extremes.log"
    failed=1
}
grep -E '^\[  (PASSED|FAILED)' "$build_dir/extremes.log" || true
# The shipped suite and its strict control through the sanitized binary: the runner and its
# workers (which inherit the preload and the options), each worker ending as it should so its
# leak check runs; the runner passes on what a worker said on its way out, and any sanitizer
# report fails the run.
bash "$source_dir/tests/suite/shipped_test.sh" "$wrapper" "$source_dir" >"$build_dir/suite.log" 2>&1 || failed=1
if grep -qE 'Sanitizer|runtime error:|suite run: worker' "$build_dir/suite.log"; then failed=1; fi
tail -"$([ "$failed" -eq 0 ] && echo 3 || echo 60)" "$build_dir/suite.log"
wait "$corpus" || failed=1
tail -"$([ "$failed" -eq 0 ] && echo 2 || echo 40)" "$build_dir/corpus.log"
echo "sanitize: leak checks for GL processes: $([ "$gl_leaks" -eq 1 ] && echo "on ($dri_driver preloaded)" || echo off)"
[ "$failed" -eq 0 ]
