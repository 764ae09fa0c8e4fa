#!/usr/bin/env bash
# docs/suite.md's GitLab CI recipe, run by gitlab-ci-local (label scheduler, only with
# -DSHADELAB_SCHEDULER_TESTS=ON: npm's registry, and apt for rsync when missing): the
# .gitlab-ci.yml between the recipe's fences, as the doc shows it, in a git repository of its own
# holding the shipped suite, with shadelab on PATH. Each job runs in a folder of its own
# (--shell-isolation), so the merge sees the shards only through their artifacts and `needs:`.
# The merged results.csv holds the unsharded run's status for every case, and the pipeline's
# verdict is the merge's. Negative controls: a case crashed in one shard (its exit 1 allowed to
# fail) still reaches the merge, which fails the pipeline with that case's crash; without a
# shard's folder the recipe's merge refuses.
# Usage: gitlab_ci_local_test.sh SHADELAB_BINARY SOURCE_DIR [BUILD_DIR]
set -euo pipefail
shadelab=$(realpath "$1")
source_dir=$(cd "$2" && pwd)
build=${3:-$(dirname "$shadelab")}
# The newest release that runs on Node 20: 4.74.0 on calls Node 22's Set.prototype.union.
version=4.73.0
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
ulimit -c 0 # the crashed case's worker leaves no core file behind

# shellcheck source=lib.sh
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

# --- gitlab-ci-local, and what its shell executor needs --------------------------------------
glcl=$build/gitlab-ci-local/node_modules/.bin/gitlab-ci-local
if [ "$("$glcl" --version 2>/dev/null)" != "$version" ]; then
    npm install --prefix "$build/gitlab-ci-local" --no-audit --no-fund \
        "gitlab-ci-local@$version" >"$work/npm.log" 2>&1 \
        || { cat "$work/npm.log"; echo "npm install gitlab-ci-local@$version failed"; exit 2; }
fi
# --shell-isolation copies the repository's tracked files into each job's folder with rsync.
command -v rsync >/dev/null \
    || DEBIAN_FRONTEND=noninteractive apt-get install -y -q rsync >/dev/null \
    || { echo "no rsync, and apt-get install rsync failed"; exit 2; }
mkdir -p "$work/bin"
ln -s "$shadelab" "$work/bin/shadelab" # the recipe's `shadelab`
export PATH=$work/bin:$PATH HOME=$work/home

# repo DIR: a git repository with one commit, holding the recipe's .gitlab-ci.yml and a checkout.
recipe '#### GitLab CI' 1 >"$work/gitlab-ci.yml" || exit 2
repo() {
    checkout "$1"
    cp "$work/gitlab-ci.yml" "$1/.gitlab-ci.yml"
    git -C "$1" init -q -b main
    git -C "$1" remote add origin https://gitlab.example.com/shadelab/shadelab.git
    git -C "$1" add -A
    git -C "$1" -c user.name=test -c user.email=test@example.com commit -q -m recipe
}
# pipeline NAME ARGS...: gitlab-ci-local's whole pipeline in $work/NAME, under a watchdog; its
# output in $work/NAME.log, its exit status in $rc.
pipeline() {
    local name=$1
    shift
    repo "$work/$name"
    rc=0
    (cd "$work/$name" && timeout -k 5 600 "$glcl" --shell-isolation --no-color "$@") \
        >"$work/$name.log" 2>&1 || rc=$?
}
# job_ended NAME JOB VERDICT: the pipeline's summary lists JOB with VERDICT (PASS, WARN, FAIL).
job_ended() {
    grep -qE "^ $3  $2( |\$)" "$work/$1.log" && pass \
        || fail "$1: job '$2' did not end $3:" \
            "$(grep -E "^ (PASS|WARN|FAIL)  " "$work/$1.log" | tr '\n' ' ')"
}

# --- the unsharded run, and the pipeline -----------------------------------------------------
checkout "$work/base"
rc=0
(cd "$work/base" && timeout -k 5 120 shadelab suite run tests/suite/shipped.toml --out out/all) \
    >"$work/base.out" 2>&1 || rc=$?
[ "$rc" -eq 0 ] && pass || fail "the unsharded run: exit $rc: $(tail -3 "$work/base.out")"

pipeline clean
expect clean 0 "$rc" "gitlab-ci-local's exit status"
[ "$rc" -eq 0 ] || tail -20 "$work/clean.log"
for k in 1 2 3 4; do
    # CI_NODE_INDEX and CI_NODE_TOTAL: the shard's K/N, from 1
    summary="suite shipped shard $k/4: [0-9]* of 132 cases: .*; nothing unexpected"
    grep -q "^suite-shard: \[$k/4\] *> $summary\$" "$work/clean.log" && pass \
        || fail "clean: job $k/4 ran no shard $k/4: $(grep -F "[$k/4]" "$work/clean.log" | tail -3)"
    job_ended clean "suite-shard: \[$k/4\]" PASS
done
job_ended clean suite-merge PASS
summary='suite shipped: 4 shards merged: 132 cases: .*; nothing unexpected'
grep -q "^suite-merge *> $summary\$" "$work/clean.log" && pass \
    || fail "clean: the merge's summary: $(grep '^suite-merge ' "$work/clean.log" | tail -3)"
# The merged folder, as the merge job's artifacts (copied back into the repository)
same_statuses clean "$work/clean/out/merged/results.csv" "$work/base/out/all/results.csv"
junit=$work/clean/out/merged/junit.xml # what the recipe's reports: names
grep -qs '<testsuite name="shipped" tests="132" failures="0" errors="0"' "$junit" && pass \
    || fail "clean: the merged junit.xml: $(head -3 "$junit" 2>&1)"

# --- a shard that finds a failure: allowed to fail, and the merge gives the verdict ----------
crashed=$(sed -n 78p <(csvq "$work/base/out/all/results.csv" status | cut -d, -f1))
pipeline crash --variable "SHADELAB_SUITE_WORKER_FAULT=abort:$crashed"
expect crash 1 "$rc" "gitlab-ci-local's exit status"
[ "$rc" -eq 1 ] || tail -20 "$work/crash.log"
shard=$(grep -o "^suite-shard: \[[1-4]/4\] *> suite: crash $crashed:" "$work/crash.log" \
    | grep -o '[1-4]/4' | head -1)
[ -n "$shard" ] && pass || fail "crash: no shard reported the crash of $crashed"
for k in 1 2 3 4; do
    if [ "$k/4" = "$shard" ]; then ended=WARN; else ended=PASS; fi
    job_ended crash "suite-shard: \[$k/4\]" $ended
done
job_ended crash suite-merge FAIL
# its exit 1, failures found (2 would be a refusal)
grep -q '^suite-merge *finished in .* FAIL 1 *$' "$work/crash.log" && pass \
    || fail "crash: the merge did not exit 1: $(grep '^suite-merge *finished' "$work/crash.log")"
same_statuses crash "$work/crash/out/merged/results.csv" "$work/base/out/all/results.csv" "$crashed"

# --- a shard's folder missing: the recipe's merge line refuses --------------------------------
merge_line=$(recipe '#### GitLab CI' 1 | sed -n 's/^ *- \(shadelab suite merge .*\)$/\1/p')
mkdir -p "$work/missing/out"
for k in 1 2 4; do cp -r "$work/clean/out/shard-$k" "$work/missing/out/"; done
rc=0
(cd "$work/missing" && bash -c "$merge_line") >"$work/missing.out" 2>"$work/missing.err" || rc=$?
[ "$rc" -eq 2 ] && grep -q 'shard 3/4 is missing' "$work/missing.err" && pass \
    || fail "missing: '$merge_line' without out/shard-3: exit $rc: $(cat "$work/missing.err")"

verdict scheduler_gitlab_ci_local
