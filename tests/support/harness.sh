# The shell tests' harness, sourced by tests/*/*.sh (tests/suite/lib.sh sources it for the suite's
# and the bench's): one pair of counters, a FAIL line for each check that fails, and the verdict.
# A check calls pass or fail and the run goes on, so one run names every failure; a script ends
# with `verdict NAME`.
# shellcheck shell=bash
failures=0
passes=0
pass() { passes=$((passes + 1)); }
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
# verdict NAME: "NAME: P passed, F failed"; its status, the script's as its last command, is 0
# only when no check failed.
verdict() {
    echo "$1: $passes passed, $failures failed"
    [ "$failures" -eq 0 ]
}
