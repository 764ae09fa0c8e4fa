#!/usr/bin/env bash
# Builds the libFuzzer target with clang (AddressSanitizer + UndefinedBehaviorSanitizer) in its
# own build folder and fuzzes glTF loading for a bounded time from a seed corpus: the
# project's assets and the Khronos samples. Fails on any crash or sanitizer report.
# Usage: run_fuzz.sh SOURCE_DIR BUILD_DIR [SECONDS]
set -euo pipefail
source_dir=$(cd "$1" && pwd)
build_dir=$2
seconds=${3:-60}
command -v clang++ >/dev/null || { echo "FAIL: clang++ is missing (cmake/debian-packages.txt)"; exit 1; }
cmake -S "$source_dir" -B "$build_dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DSHADELAB_FUZZ=ON >/dev/null
cmake --build "$build_dir" --target shadelab_fuzz_gltf --parallel 2 >/dev/null
corpus="$build_dir/fuzz-corpus"
mkdir -p "$corpus"
for seed in "$source_dir"/assets/*.gltf /usr/share/assimp/models/glTF2/*/*.gltf \
            /usr/share/assimp/models/glTF2/*/*.glb; do
    [ -f "$seed" ] && [ "$(stat -c %s "$seed")" -lt 200000 ] && cp "$seed" "$corpus/" 2>/dev/null || true
done
cd "$build_dir"
export LSAN_OPTIONS="suppressions=$source_dir/tests/fuzz/lsan.supp:print_suppressions=0"
# Leaks in a process that is fuzzing are reported by libFuzzer itself; -rss_limit_mb keeps a
# file that asks for huge allocations from eating the machine.
if ./shadelab_fuzz_gltf -max_total_time="$seconds" -rss_limit_mb=2048 -timeout=10 \
    -print_final_stats=1 "$corpus" >fuzz.log 2>&1; then
    grep '^stat::' fuzz.log
    echo "fuzz: 1 passed, 0 failed"
else
    tail -40 fuzz.log
    echo "fuzz: the input that failed is in $build_dir (crash-*, leak-*, timeout-*, oom-*)"
    echo "fuzz: 0 passed, 1 failed"
    exit 1
fi
