#!/usr/bin/env bash
# Issue 43's goals for the viewer's panes, measured (not a test): glmark2's cat (Debian's
# glmark2-data, made glTF by assimp-utils' `assimp export`), three panes (flat, Gouraud, Phong)
# at 1920x1080 under Xvfb, the camera turning 5 degrees a frame, uncapped (--frames):
#   1. the frame rate of the three panes;
#   2. with E on (each pane's heat map against the Phong pane, made on E's thread): the frame
#      rate, and how many heat maps a second caught up with the moving camera.
# Medians of ROUNDS runs of 300 frames. Usage: measure_panes.sh BUILD_DIR [ROUNDS]
set -euo pipefail
shadelab=${1:?usage: measure_panes.sh BUILD_DIR [ROUNDS]}/shadelab
rounds=${2:-3}
cat3ds=/usr/share/glmark2/models/cat.3ds
[ -f "$cat3ds" ] || { echo "measure_panes: $cat3ds missing (apt-get install glmark2-data)" >&2; exit 1; }
command -v assimp >/dev/null || { echo "measure_panes: assimp missing (apt-get install assimp-utils)" >&2; exit 1; }
work=$(mktemp -d)
Xvfb -displayfd 3 -screen 0 1920x1080x24 -nolisten tcp 3>"$work/display" 2>/dev/null &
xvfb=$!
trap 'kill $xvfb 2>/dev/null; rm -rf "$work"' EXIT
for _ in $(seq 50); do [ -s "$work/display" ] && break; sleep 0.1; done
export DISPLAY=":$(cat "$work/display")"
assimp export "$cat3ds" "$work/cat.gltf" -fgltf2 >/dev/null
median() { sort -g | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }

for round in $(seq "$rounds"); do
    for keys in 'Left*300' 'E,Left*299'; do
        name=$([ "$keys" = 'Left*300' ] && echo panes || echo error)
        start=$(date +%s.%N)
        "$shadelab" view "$work/cat.gltf" --size 1920x1080 --panes flat,gouraud,phong --frames 300 \
            --keys "$keys" >"$work/$name.log" 2>/dev/null
        end=$(date +%s.%N)
        sed -n 's/.* median \([0-9.]*\) ms,.*/\1/p' "$work/$name.log" >>"$work/$name-median"
        if [ "$name" = error ]; then
            maps=$(sed -n 's/^E: \([0-9]*\) heat maps.*/\1/p' "$work/$name.log")
            awk -v m="$maps" -v a="$start" -v b="$end" 'BEGIN { printf "%.2f\n", m / (b - a) }' >>"$work/maps-per-second"
            sed -n 's/^E: .*(median \([0-9.]*\) ms.*/\1/p' "$work/$name.log" >>"$work/map-ms"
        fi
    done
done
triangles=$(sed -n 's/.*; \([0-9]*\) triangles in each.*/\1/p' "$work/panes.log")
panes=$(median <"$work/panes-median") error=$(median <"$work/error-median")
echo "glmark2's cat ($triangles triangles), 3 panes at 1920x1080, the camera turning, medians of $rounds runs of 300 frames:"
awk -v p="$panes" 'BEGIN { printf "  panes: median frame %.2f ms (%.1f fps)\n", p, 1000 / p }'
awk -v p="$error" -v r="$(median <"$work/maps-per-second")" -v m="$(median <"$work/map-ms")" \
    'BEGIN { printf "  with E: median frame %.2f ms (%.1f fps); %.1f heat maps a second (each %.1f ms on its thread)\n", p, 1000 / p, r, m }'
echo "$(date -u +%Y-%m-%d), load $(cut -d' ' -f1-3 /proc/loadavg)"
