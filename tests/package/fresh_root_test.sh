#!/usr/bin/env bash
# The Debian package on a machine that has never seen shadelab: a fresh Debian 12 root
# (debootstrap --variant=minbase bookworm), `apt-get install ./shadelab_*.deb` from the Debian
# mirror, then render on egl and on osmesa, compare (a textured model, a heat map: the image
# module), bench --quick (its charts: the font and the chart module), info, view --help and the
# man pages.
#
# Slow (minutes: debootstrap once, then apt's downloads) and needs root and the network, so it
# is label fresh-root, added only with -DSHADELAB_FRESH_ROOT_TESTS=ON (docs/install.md):
#   cmake -S . -B build -DSHADELAB_FRESH_ROOT_TESTS=ON && ctest --test-dir build -L fresh-root
# The debootstrapped base is kept in SHADELAB_FRESH_ROOT_BASE (default BUILD_DIR/fresh-root-base)
# and copied for each run, so only the first run pays for debootstrap.
# Usage: fresh_root_test.sh BUILD_DIR
set -u
build_dir=$(cd "$1" && pwd)
base=${SHADELAB_FRESH_ROOT_BASE:-$build_dir/fresh-root-base}
mirror=${SHADELAB_DEBIAN_MIRROR:-http://deb.debian.org/debian}

die() { echo "fresh-root: $*" >&2; exit 1; }
[ "$(id -u)" -eq 0 ] || die "needs root (debootstrap, chroot, mount)"
command -v debootstrap >/dev/null || die "needs debootstrap (apt-get install debootstrap)"

work=$(mktemp -d /var/tmp/shadelab-fresh-root.XXXXXX)
root=$work/root
mounted=()
cleanup() {
    local point
    for point in "${mounted[@]}"; do umount -l "$point" 2>/dev/null; done
    # Never remove a tree with something still mounted in it (it would remove /dev's files).
    if grep -q " $work/" /proc/mounts; then
        echo "fresh-root: $work still has mounts; left in place" >&2
    else
        rm -rf "$work"
    fi
}
trap cleanup EXIT

if [ ! -x "$base/bin/bash" ]; then
    echo "fresh-root: debootstrap --variant=minbase bookworm $base (once)"
    rm -rf "$base.partial"
    debootstrap --variant=minbase bookworm "$base.partial" "$mirror" >"$work/debootstrap.log" 2>&1 \
        || die "debootstrap failed: $(tail -3 "$work/debootstrap.log")"
    mv "$base.partial" "$base"
fi

cpack --config "$build_dir/CPackConfig.cmake" -B "$work/cpack" >"$work/cpack.log" 2>&1 \
    || die "cpack failed: $(tail -3 "$work/cpack.log")"
deb=$(ls "$work"/cpack/shadelab_*.deb | head -1)
[ -f "$deb" ] || die "cpack wrote no package"

cp -a "$base" "$root"
cp /etc/resolv.conf "$root/etc/resolv.conf"
cp "$deb" "$root/tmp/"
for point in dev proc sys; do
    mount --bind "/$point" "$root/$point" || die "mount --bind /$point failed"
    mounted+=("$root/$point")
done

# Inside the root: every check prints "ok: ..." or "FAIL: ..."; the script fails on the first.
cat >"$root/tmp/check.sh" <<'EOF'
set -u
fail() { echo "FAIL: $*"; exit 1; }
ok() { echo "ok: $*"; }
command -v shadelab >/dev/null && fail "shadelab is installed before the package: the root is not fresh"
export DEBIAN_FRONTEND=noninteractive
apt-get update -q >/tmp/apt.log 2>&1 || fail "apt-get update: $(tail -2 /tmp/apt.log)"
cd /tmp
apt-get install -y -q ./shadelab_*.deb >>/tmp/apt.log 2>&1 || fail "apt-get install ./shadelab_*.deb: $(tail -5 /tmp/apt.log)"
ok "apt-get install ./$(ls shadelab_*.deb)"
shadelab --version || fail "shadelab --version"
shadelab render -o egl.png --size 160x120 && [ -s egl.png ] || fail "render (egl)"
ok "render (egl)"
shadelab render --backend osmesa -o osmesa.png --size 160x120 && [ -s osmesa.png ] || fail "render --backend osmesa"
ok "render --backend osmesa"
assets=/usr/share/shadelab/assets
shadelab compare $assets/teapot.gltf --mode all --size 160x120 >compare.out || fail "compare teapot: $(tail -3 compare.out)"
[ "$(grep -c '^result: PASS' compare.out)" -eq 3 ] || fail "compare teapot: not 3 PASS: $(cat compare.out)"
ok "compare teapot (egl against cpu), three modes"
shadelab compare --backend osmesa $assets/plane.gltf --size 160x120 --heatmap heat.png >plane.out \
    && [ -s heat.png ] || fail "compare --backend osmesa of the textured plane with --heatmap: $(tail -3 plane.out)"
ok "compare (osmesa against cpu) of the textured plane, with a heat map"
shadelab diff egl.png osmesa.png >diff.out; [ $? -le 1 ] || fail "diff egl.png osmesa.png: $(cat diff.out)"
ok "diff"
# A suite over the installed assets: the installed binary starts itself as its workers.
printf '[defaults]\nmodes = ["flat", "phong"]\n[[models]]\npath = "%s/*.gltf"\n' "$assets" >suite.toml
shadelab suite run suite.toml --out suite >suite.out 2>&1 || fail "suite run over the installed assets: $(tail -3 suite.out)"
[ "$(grep -c . suite/results.csv)" -eq 11 ] || fail "suite run: $(grep -c . suite/results.csv) lines in results.csv, not 11"
ok "suite run of the installed assets (10 cases in workers)"
shadelab bench --quick --no-progress --out bench >bench.log 2>&1 || fail "bench --quick: $(tail -3 bench.log)"
ls bench/pareto.png bench/pareto.svg >/dev/null 2>&1 || fail "bench --quick wrote no PNG and SVG chart: $(ls bench)"
ok "bench --quick (the chart module: $(ls bench/*.png | wc -l) PNGs, $(ls bench/*.svg | wc -l) SVGs)"
shadelab info >info.out 2>&1 || fail "info: $(cat info.out)"
ok "info"
shadelab view --help | grep -q '^Usage: shadelab view' || fail "view --help"
ok "view --help"
for page in shadelab shadelab-render shadelab-compare shadelab-view; do
    [ -f /usr/share/man/man1/$page.1.gz ] || fail "no man page $page(1)"
done
ok "man pages"
[ -f /usr/share/bash-completion/completions/shadelab ] && [ -f /usr/share/zsh/vendor-completions/_shadelab ] \
    || fail "no completion scripts"
ok "completion scripts"
echo "all checks passed"
EOF
chroot "$root" /bin/bash /tmp/check.sh
status=$?
[ "$status" -eq 0 ] && echo "fresh-root: the package installs and runs on a fresh Debian 12 root"
exit "$status"
