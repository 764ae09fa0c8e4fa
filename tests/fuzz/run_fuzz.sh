#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (AddressSanitizer + UndefinedBehaviorSanitizer) in their
# own build folder and fuzzes each from a seed corpus built afresh each run:
#   shadelab_fuzz_gltf       glTF loading: the project's assets, Debian's assimp test models, the
#                            hostile classes that shadelab_hostile_files --seeds writes, and the
#                            regression inputs in tests/fuzz/regressions/;
#   shadelab_fuzz_ci_inputs  the files CI jobs from strangers hand shadelab (suite files,
#                            expectations, CSV, results.csv, run.json, report.json): a few valid
#                            files per reader, written below, and tests/fuzz/regressions-ci/.
# Fails on any crash, leak, sanitizer report, time-out or memory limit in either.
#
# Usage: run_fuzz.sh SOURCE_DIR BUILD_DIR --runs N      (CI: the same verdict on every run)
#        run_fuzz.sh SOURCE_DIR BUILD_DIR --seconds S   (long random fuzzing, label long)
#
# --runs is deterministic: seed 1, N inputs, the corpus folder rebuilt, no reloading, and
# address-space randomisation off (setarch -R), because libFuzzer's comparison tracing feeds
# pointer values into its mutations; where setarch cannot turn it off, comparison tracing is
# off instead (-use_cmp=0), which is deterministic too. Each input may take 120 s, far beyond
# the milliseconds one takes, so a loaded machine cannot turn a pass into a time-out.
# --seconds seeds from the clock and keeps what it finds in BUILD_DIR: copy a finding into
# tests/fuzz/regressions/ (a ci-* one into tests/fuzz/regressions-ci/) after fixing it, and
# every CI run replays it. --seconds S fuzzes glTF for S seconds and the CI inputs for S/10, at
# most 300 s: the fuzz_long test allows 900 s beyond S (tests/CMakeLists.txt).
set -euo pipefail
trap 'echo "fuzz: stopped at line $LINENO by: $BASH_COMMAND (exit $?)" >&2' ERR
source_dir=$(cd "$1" && pwd)
build_dir=$2
mode=${3:---runs}
amount=${4:-30000}
case "$mode" in
--runs | --seconds) ;;
*) echo "usage: run_fuzz.sh SOURCE_DIR BUILD_DIR --runs N | --seconds S" >&2; exit 2 ;;
esac
command -v clang++ >/dev/null || { echo "FAIL: clang++ is missing (cmake/debian-packages.txt)"; exit 1; }
cmake -S "$source_dir" -B "$build_dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DSHADELAB_FUZZ=ON >/dev/null
cmake --build "$build_dir" --target shadelab_fuzz_gltf shadelab_fuzz_ci_inputs shadelab_hostile_files \
    --parallel 2 >/dev/null
build_dir=$(cd "$build_dir" && pwd)
# shellcheck source=../support/symbolizer.sh
source "$source_dir/tests/support/symbolizer.sh"
require_symbolizer "$build_dir/shadelab_fuzz_gltf" LLVMFuzzerTestOneInput
require_symbolizer "$build_dir/shadelab_fuzz_ci_inputs" LLVMFuzzerTestOneInput

corpus="$build_dir/fuzz-corpus"
rm -rf "$corpus"
mkdir -p "$corpus"
for seed in "$source_dir"/assets/*.gltf /usr/share/assimp/models/glTF2/*/*.gltf \
            /usr/share/assimp/models/glTF2/*/*.glb "$source_dir"/tests/fuzz/regressions/*.gl*; do
    [ -f "$seed" ] && [ "$(stat -c %s "$seed")" -lt 200000 ] && cp "$seed" "$corpus/" 2>/dev/null || true
done
"$build_dir/shadelab_hostile_files" "$corpus" --seeds
echo "fuzz: $(find "$corpus" -type f | wc -l) seed inputs"

cd "$build_dir"
export LSAN_OPTIONS="suppressions=$source_dir/tests/fuzz/lsan.supp:print_suppressions=0"
# The memory limit is docs/hostile.md's bound for the largest input the fuzzer may make
# (-max_len: the largest seed), with no output image: 464 MiB + 174 bytes per input byte, plus
# 512 MiB for AddressSanitizer (its 256 MiB quarantine of freed blocks, shadow memory,
# redzones) and libFuzzer's corpus. More than that is amplification, and a finding.
max_len=0
for seed in "$corpus"/*; do size=$(stat -c %s "$seed"); [ "$size" -gt "$max_len" ] && max_len=$size; done
rss_limit_mb=$(((464 * 1048576 + 174 * max_len) / 1048576 + 512))
echo "fuzz: inputs up to $max_len bytes, memory limit $rss_limit_mb MiB"
flags=(-max_len="$max_len" -rss_limit_mb="$rss_limit_mb" -malloc_limit_mb="$rss_limit_mb" -timeout=120
       -print_final_stats=1 -dict="$source_dir/tests/fuzz/gltf.dict" -artifact_prefix="$build_dir/")
runner=()
if [ "$mode" = --runs ]; then
    flags+=(-seed=1 -runs="$amount" -reload=0)
    if setarch -R true 2>/dev/null; then
        runner=(setarch -R)
    else
        echo "fuzz: setarch -R is not allowed here; comparison tracing off (-use_cmp=0) instead"
        flags+=(-use_cmp=0)
    fi
else
    flags+=(-max_total_time="$amount")
fi
passed=0 failed=0
if "${runner[@]}" ./shadelab_fuzz_gltf "${flags[@]}" "$corpus" >fuzz.log 2>&1; then
    grep -E 'DONE|^stat::' fuzz.log
    echo "fuzz: shadelab_fuzz_gltf passed"
    passed=$((passed + 1))
else
    tail -40 fuzz.log
    echo "fuzz: the input that failed is in $build_dir (crash-*, leak-*, timeout-*, oom-*)"
    failed=$((failed + 1))
fi

# The CI inputs' seeds: the first byte picks the reader (Reader in fuzz_ci_inputs.cpp), the rest
# is the file.
ci_corpus="$build_dir/fuzz-ci-corpus"
rm -rf "$ci_corpus"
mkdir -p "$ci_corpus"
seed() { # seed NAME SELECTOR <FILE
    { printf "\\x$2"; cat; } >"$ci_corpus/$1"
}
seed suite-shipped.toml 00 <"$source_dir/tests/suite/shipped.toml"
# The harness skips suites holding "/*" (the shipped one's glob): this one's glob matches itself.
sed 's|"\.\./\.\./assets/\*\.gltf"|"*.toml"|' "$source_dir/tests/suite/shipped.toml" | seed suite-local.toml 00
seed suite-small.json 01 <<'SUITE'
{"name": "small", "goldens": "g", "defaults": {"modes": ["phong"], "backends": ["egl", "osmesa"], "against": "golden",
 "sizes": ["32x24"], "thresholds": {"fail": "inf", "failpercent": 0.5}},
 "cameras": {"top": {"eye": [0, 3, 0], "target": [0, 0, 0], "up": [0, 0, -1], "fov": 40}, "file": {"gltf_camera": 0}},
 "models": [{"procedural": "torus:8", "cameras": ["default", "top"]}, {"path": "x.json", "name": "self"}]}
SUITE
printf 'case,status\na/b,fail\n' | seed baseline.csv 02
printf '^a/\n(x|y)+z\n' | seed skips.txt 03
printf '# known flakes\n^a/\n(x|y)+z\n' | seed flakes.txt 04
# results.csv's header from results.cpp's kColumns, so that the seeds follow a new column.
header=$(sed -n '/kColumns{/,/};/p' "$source_dir/app/suite/results.cpp" | grep -o '"[a-z_]*"' | tr -d '"' | paste -sd,)
case "$header" in
case,status,*) ;;
*) echo "FAIL: no results.csv header in app/suite/results.cpp's kColumns"; exit 1 ;;
esac
results="$header
a/b,fail,,6912,3.5,0.01,0.2,40.5,12,0.17,3,,,0.125,over,heatmaps/a/b.png,0.1.0,abc123,2024-05-01,suite run,host,llvmpipe
c/d,crash,fail,,,,,,,,,,,1.5,\"worker crashed, \"\"signal 11\"\"\",,0.1.0,abc123,2024-05-01,shadelab suite run,host,
"
printf '%s' "$results" | seed results.csv 06
printf '%s' "$results" | seed csv-results.csv 05
printf 'case,status\r\na/b,fail\r\n"x,""y""\nz",\r\n' | seed csv-quoted.csv 05
# The reader writes the bytes as both run.json and report.json: a seed for each.
seed run.json 07 <<'RUN'
{"suite": "s.toml", "name": "s", "hash": "4f2a9c", "cases": 4, "shard": "1/2", "split": "hash", "indices": [0, 2],
 "names": ["a/b/phong/egl/96x72/default", "c/d"]}
RUN
seed report.json 07 <<'REPORT'
{"complete": true, "seconds": 1.5, "jobs": 2, "workers_started": 3, "worker_start_seconds": 0.25,
 "suite": {"name": "s", "file": "s.toml", "hash": "4f2a9c", "cases": 4}, "failing": 1,
 "provenance": {"shadelab_version": "0.1.0", "commit": "abc123", "date": "2024-05-01T10:00:00Z",
                "command_line": "shadelab suite run s.toml", "machine": "host", "drivers": {"egl": "llvmpipe"}}}
REPORT
for seed in "$source_dir"/tests/fuzz/regressions-ci/*; do
    [ -f "$seed" ] && [ "$(basename "$seed")" != README.md ] && cp "$seed" "$ci_corpus/" || true
done
echo "fuzz: $(find "$ci_corpus" -type f | wc -l) seed inputs for the CI inputs"

# The readers bound what they hold by their input (docs/hostile.md, "Folders and files from
# CI"): the most a 64 KiB input can ask for is a suite of a million cases, 1.3 GiB under
# AddressSanitizer here. So 2048 MiB, with room for ASan's quarantine and libFuzzer's corpus;
# more is amplification, a finding. 64 KiB is far past every seed: room for long lists, names
# and patterns. An input takes milliseconds, so 60 s is a hang; only that million-case suite
# takes longer (88 s here, 7 s without the sanitizers), and no run has made one.
ci_flags=(-max_len=65536 -rss_limit_mb=2048 -malloc_limit_mb=2048 -timeout=60 -print_final_stats=1
          -artifact_prefix="$build_dir/ci-")
# Three fifths of glTF's count: 30,000 of the test's 50,000 take 17 s here on an idle machine and
# about 50 s while a build runs beside them, within the minute this target may add to the test.
ci_runs=$((amount * 3 / 5))
if [ "$mode" = --runs ]; then
    ci_flags+=(-seed=1 -runs="$ci_runs" -reload=0)
    if [ ${#runner[@]} -eq 0 ]; then ci_flags+=(-use_cmp=0); fi
else
    ci_seconds=$((amount / 10 > 300 ? 300 : amount / 10 < 1 ? 1 : amount / 10))
    ci_flags+=(-max_total_time="$ci_seconds")
fi
# Where the harness writes each input's files: a name fixed per build folder (fuzz_ci_inputs.cpp).
# Removed before the run too: what a run left there would change the first input's allocations,
# and through comparison tracing the mutations.
export SHADELAB_FUZZ_CI_DIR="${TMPDIR:-/tmp}/shadelab-fuzz-ci-$(basename "$build_dir")"
rm -rf "$SHADELAB_FUZZ_CI_DIR"
if "${runner[@]}" ./shadelab_fuzz_ci_inputs "${ci_flags[@]}" "$ci_corpus" >fuzz-ci.log 2>&1; then
    grep -E 'DONE|^stat::' fuzz-ci.log
    echo "fuzz: shadelab_fuzz_ci_inputs passed"
    passed=$((passed + 1))
else
    tail -40 fuzz-ci.log
    echo "fuzz: the input that failed is in $build_dir (ci-crash-*, ci-leak-*, ci-timeout-*, ci-oom-*)"
    failed=$((failed + 1))
fi
rm -rf "$SHADELAB_FUZZ_CI_DIR"
echo "fuzz: $passed passed, $failed failed"
if [ "$failed" -ne 0 ]; then exit 1; fi
