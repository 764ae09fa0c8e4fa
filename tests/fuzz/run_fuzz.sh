#!/usr/bin/env bash
# Builds the libFuzzer target with clang (AddressSanitizer + UndefinedBehaviorSanitizer) in its
# own build folder and fuzzes glTF loading from a seed corpus built afresh each run: the
# project's assets, Debian's assimp test models, the hostile classes that
# shadelab_hostile_files --seeds writes, and the regression inputs in tests/fuzz/regressions/. Fails on
# any crash, leak, sanitizer report, time-out or memory limit.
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
# tests/fuzz/regressions/ (after fixing it) and every CI run replays it.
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
cmake --build "$build_dir" --target shadelab_fuzz_gltf shadelab_hostile_files --parallel 2 >/dev/null
build_dir=$(cd "$build_dir" && pwd)
# shellcheck source=../support/symbolizer.sh
source "$source_dir/tests/support/symbolizer.sh"
require_symbolizer "$build_dir/shadelab_fuzz_gltf" LLVMFuzzerTestOneInput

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
if "${runner[@]}" ./shadelab_fuzz_gltf "${flags[@]}" "$corpus" >fuzz.log 2>&1; then
    grep -E 'DONE|^stat::' fuzz.log
    echo "fuzz: 1 passed, 0 failed"
else
    tail -40 fuzz.log
    echo "fuzz: the input that failed is in $build_dir (crash-*, leak-*, timeout-*, oom-*)"
    echo "fuzz: 0 passed, 1 failed"
    exit 1
fi
