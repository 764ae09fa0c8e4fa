#!/usr/bin/env bash
# Issue 42's goal for --reruns, measured (not a test): a case that fails at random one run in
# two (the test-only fault fail-random:0.5:SEED:CASE), over TRIALS seeds, run with --reruns 3.
# Of the trials whose first run failed, how many end as flake (1 - 0.5^3 = 87.5% expected) and
# how many as fail; then the same with a case that always fails (fail-every:1), which must
# never be a flake. Usage: measure_flakes.sh BUILD_DIR [TRIALS]
set -u
shadelab=$1/shadelab
trials=${2:-200}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cat >"$work/one.toml" <<'TOML'
[defaults]
modes = ["phong"]
sizes = ["32x24"]
[[models]]
procedural = "sphere:8"
TOML
victim=sphere-8/phong/egl/32x24/default
count() { # FAULT: prints "first-failed flake fail"
    local first=0 flake=0 failed=0 seed status detail
    for seed in $(seq 1 "$trials"); do
        rm -rf "$work/out"
        SHADELAB_SUITE_WORKER_FAULT=${1//SEED/$seed} "$shadelab" suite run "$work/one.toml" --out "$work/out" \
            -j 1 --reruns 3 >/dev/null 2>&1
        status=$(awk -F, 'NR == 2 { print $2 }' "$work/out/results.csv")
        detail=$(awk -F, 'NR == 2 { print $15 }' "$work/out/results.csv")
        case $status in
            flake) first=$((first + 1)) flake=$((flake + 1)) ;;
            fail) first=$((first + 1)) failed=$((failed + 1)) ;;
        esac
        : "$detail"
    done
    echo "$first $flake $failed"
}
read -r first flake failed < <(count "fail-random:0.5:SEED:$victim")
echo "fail-random 0.5, --reruns 3, $trials seeds: first run failed in $first; flake $flake ($(awk -v a="$flake" -v b="$first" 'BEGIN { printf "%.1f", b ? 100 * a / b : 0 }')%), fail $failed"
trials=20
read -r first flake failed < <(count "fail-every:1:$victim")
echo "fail-every 1 (always), --reruns 3, $trials runs: flake $flake, fail $failed"
