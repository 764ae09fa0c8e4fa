#!/usr/bin/env bash
# --mode auto's prediction held to what it draws over a sweep of procedural cells: each run of
# `render --verify` draws the predicted choice and a fresh Phong image on egl and reports a
# primitive over budget or measured above its bound (docs/auto.md "Fewer triangles"). Prints a
# line per run and, last, how many runs broke either.
#
#   app/measure/measure_auto_verify.sh BUILD_DIR
#
# The sweep: sphere and torus at 64, 256 and 1024, the teapot at 16, 32 and 64; 640x480 and
# 1920x1080; E = 1, 2, 4, 8; the default view and two others. 216 runs, about 10 minutes here.
set -euo pipefail
build=${1:?usage: measure_auto_verify.sh BUILD_DIR}
shadelab="$build/shadelab"
image=$(mktemp --suffix=.png)
trap 'rm -f "$image"' EXIT
runs=0
broken=0
for spec in sphere:64 sphere:256 sphere:1024 torus:64 torus:256 torus:1024 teapot:16 teapot:32 teapot:64; do
    for size in 640x480 1920x1080; do
        for budget in 1 2 4 8; do
            for view in default -1,0.2,0.3 0.1,1,0.1; do
                direction=()
                [ "$view" = default ] || direction=(--view-direction "$view")
                rc=0
                out=$("$shadelab" render --procedural "$spec" --size "$size" --mode auto \
                    --max-error "$budget" "${direction[@]}" --verify -o "$image" 2>&1) || rc=$?
                bad=$(grep -c 'over the budget\|above its predicted bound' <<<"$out" || true)
                chosen=$( (grep -o 'verify: predicted [^;]* at [0-9.]* ms' <<<"$out" || true) | head -1 | sed 's/^verify: predicted //; s/ at [0-9.]* ms$//')
                echo "$spec $size E$budget view $view: exit $rc, $bad broken, $chosen"
                runs=$((runs + 1))
                if [ "$rc" != 0 ] || [ "$bad" != 0 ]; then broken=$((broken + 1)); fi
            done
        done
    done
done
echo "$runs runs, $broken over budget or above their bound"
