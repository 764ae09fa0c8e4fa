#!/usr/bin/env bash
# What `cmake --install` and the Debian package hold (cmake/Install.cmake, cmake/Package.cmake),
# without installing anything on this machine:
#   - an install into DESTDIR under an unusual prefix runs from there: its RUNPATH finds the
#     image module it installed (compare --heatmap and a textured model load it), the man pages
#     are one per command `shadelab --help` lists, the completion scripts complete;
#   - the .deb's file list and control fields (check_package below), with a negative control: a
#     doctored package that lacks a man page and a declared dependency is refused.
# The slow proof, installing the .deb with apt into a fresh Debian root, is fresh_root_test.sh.
# Usage: package_test.sh BUILD_DIR
set -u
build_dir=$(cd "$1" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# shellcheck source-path=SCRIPTDIR source=../support/harness.sh
source "$(dirname "${BASH_SOURCE[0]}")/../support/harness.sh"

shadelab=$build_dir/shadelab
# The commands, as the binary lists them (man pages and completion follow the same list).
mapfile -t commands < <("$shadelab" --help | sed -n '/^Subcommands:/,/^$/p' | sed -n 's/^  \([a-z][a-z0-9-]*\) .*/\1/p')
[ "${#commands[@]}" -ge 7 ] || fail "shadelab --help lists ${#commands[@]} commands: ${commands[*]}"

# --- cmake --install into DESTDIR, prefix /opt/sl ------------------------------------------
stage=$work/stage
prefix=/opt/sl
if DESTDIR=$stage cmake --install "$build_dir" --prefix "$prefix" >"$work/install.log" 2>&1; then pass
else fail "cmake --install: $(tail -3 "$work/install.log")"; fi
root=$stage$prefix
installed=$root/bin/shadelab
for path in bin/shadelab lib/shadelab/libshadelab-oiio.so lib/shadelab/libshadelab-cairo.so \
            share/bash-completion/completions/shadelab \
            share/zsh/site-functions/_shadelab share/doc/shadelab/README.md share/doc/shadelab/copyright \
            share/doc/shadelab/docs/DESIGN.md share/doc/shadelab/docs/images/default-phong.png \
            share/shadelab/assets/teapot.gltf share/shadelab/assets/plane-checker.png \
            share/man/man1/shadelab.1.gz; do
    [ -f "$root/$path" ] && pass || fail "cmake --install did not install $prefix/$path"
done
# Outside /usr, zsh's packaged folder is not in its fpath: site-functions, not vendor-completions.
[ ! -e "$root/share/zsh/vendor-completions" ] && pass || fail "a $prefix install wrote share/zsh/vendor-completions"
# The install holds no build paths: its RUNPATH is relative to the binary.
runpath=$(readelf -d "$installed" | sed -n 's/.*(RUNPATH).*\[\(.*\)\]/\1/p')
[ "$runpath" = '$ORIGIN/../lib/shadelab' ] && pass || fail "installed RUNPATH is '$runpath'"
# The installed binary loads the installed module, not the build tree's: move the build's away
# from its search path by running from the stage only (the build RUNPATH is gone, checked above).
cd "$work" || exit 2
if "$installed" compare "$root/share/shadelab/assets/plane.gltf" --size 64x48 --heatmap "$work/heat.png" \
        >"$work/compare.out" 2>&1 && [ -s "$work/heat.png" ]; then pass
else fail "installed compare of the textured plane with --heatmap: $(tail -2 "$work/compare.out")"; fi
LD_DEBUG=files "$installed" diff "$work/heat.png" "$work/heat.png" 2>"$work/ld.log" >/dev/null
grep -q "needed by $root/bin/../lib/shadelab/libshadelab-oiio.so" "$work/ld.log" && pass \
    || fail "the installed binary did not load $prefix/lib/shadelab/libshadelab-oiio.so"
# One man page per command, each naming its command, and shadelab's own.
for command in "${commands[@]}"; do
    page=$root/share/man/man1/shadelab-$command.1.gz
    if [ -f "$page" ] && gzip -t "$page" && zcat "$page" | grep -q "^\.TH SHADELAB-${command^^} \"1\""; then pass
    else fail "no man page shadelab-$command(1) (or it does not name its command)"; fi
done
# A command's commands have pages of their own (git's git-submodule is one page; shadelab's
# suite run and suite list are two), made from their own --help.
for page in suite-run suite-list suite-merge; do
    [ -f "$root/share/man/man1/shadelab-$page.1.gz" ] && pass || fail "no man page shadelab-$page(1)"
done
zcat "$root/share/man/man1/shadelab-suite-run.1.gz" | grep -q -- 'update\\-goldens' && pass \
    || fail "shadelab-suite-run(1) lacks suite run's --update-goldens"
zcat "$root/share/man/man1/shadelab-render.1.gz" | grep -q -- 'output PNG' && pass \
    || fail "shadelab-render(1) lacks render's --output (not made from render --help?)"
# bash: the script completes render's --mode and help's commands.
completion=$root/share/bash-completion/completions/shadelab
got=$(bash -c 'source "$1"; COMP_WORDS=(shadelab render --mode ""); COMP_CWORD=3; _shadelab; echo "${COMPREPLY[*]}"' _ "$completion")
[ "$got" = "flat gouraud phong all auto" ] && pass || fail "bash completion of render --mode gave '$got'"
got=$(bash -c 'source "$1"; COMP_WORDS=(shadelab help re); COMP_CWORD=2; _shadelab; echo "${COMPREPLY[*]}"' _ "$completion")
[ "$got" = "render" ] && pass || fail "bash completion of 'help re' gave '$got'"
got=$(bash -c 'source "$1"; COMP_WORDS=(shadelab suite run x.toml --res); COMP_CWORD=4; _shadelab; echo "${COMPREPLY[*]}"' _ "$completion")
[ "$got" = "--resume" ] && pass || fail "bash completion of 'suite run x.toml --res' gave '$got'"
# zsh: the script parses (its completions are checked in tests/unit/completion_test.cpp).
if zsh -n "$root/share/zsh/site-functions/_shadelab" 2>"$work/zsh.err"; then pass
else fail "zsh -n _shadelab: $(head -2 "$work/zsh.err")"; fi

# --- the .deb -------------------------------------------------------------------------------
# check_package DEB: one line per problem with the package's files or control fields.
check_package() {
    local deb=$1 problems=0
    problem() { echo "$deb: $*"; problems=$((problems + 1)); }
    dpkg-deb -c "$deb" | awk '{print $NF}' | sed 's|^\./|/|' >"$work/files" || problem "not a package"
    dpkg-deb -f "$deb" >/dev/null || problem "no control file"
    field() { dpkg-deb -f "$deb" "$1" 2>/dev/null; }
    [ "$(field Package)" = shadelab ] || problem "Package is '$(field Package)'"
    [ "$(field Version)" = "$("$shadelab" --version | sed -n 's/^shadelab \([0-9.]*\).*/\1/p')" ] \
        || problem "Version '$(field Version)' is not shadelab --version's"
    [ "$(field Architecture)" = "$(dpkg --print-architecture)" ] || problem "Architecture is '$(field Architecture)'"
    [ -n "$(field Maintainer)" ] || problem "no Maintainer"
    [ "$(field Section)" = graphics ] || problem "Section is '$(field Section)'"
    field Description | grep -q 'Gouraud' || problem "no Description"
    # Dependencies: dpkg-shlibdeps' of the program (libEGL, libpng) and of the modules
    # (OpenImageIO, cairo), and the ones declared by hand for what shadelab opens with dlopen.
    local depends
    depends=$(field Depends | tr ',' '\n' | sed 's/^ *//; s/ .*//')
    for package in libc6 libegl1 libpng16-16 libopenimageio2.4 libcairo2 libosmesa6 libglfw3 libgles2 libgl1-mesa-dri fonts-dejavu-core; do
        grep -qx "$package" <<<"$depends" || problem "Depends lacks $package"
    done
    local expected=(/usr/bin/shadelab /usr/lib/shadelab/libshadelab-oiio.so /usr/lib/shadelab/libshadelab-cairo.so
                    /usr/share/bash-completion/completions/shadelab /usr/share/zsh/vendor-completions/_shadelab
                    /usr/share/doc/shadelab/copyright /usr/share/doc/shadelab/README.md
                    /usr/share/doc/shadelab/docs/usage.md /usr/share/shadelab/assets/sphere.gltf
                    /usr/share/man/man1/shadelab.1.gz)
    for command in "${commands[@]}" suite-run suite-list suite-merge; do expected+=("/usr/share/man/man1/shadelab-$command.1.gz"); done
    for path in "${expected[@]}"; do grep -qx -- "$path" "$work/files" || problem "lacks $path"; done
    # Nothing of the build's own: one program, its two modules, no tests, benchmarks, static
    # libraries, headers or build paths, nothing outside shadelab's folders.
    local extra
    extra=$(grep -E '^/usr/(bin|lib/shadelab)/.' "$work/files" | grep -vxE '/usr/bin/shadelab|/usr/lib/shadelab/libshadelab-(oiio|cairo).so')
    extra+=$(grep -vE '^/usr/(bin|lib/shadelab|share/(man/man1|bash-completion/completions|zsh/vendor-completions|doc/shadelab|shadelab))(/|$)|^/(usr/((lib|share|share/zsh|share/bash-completion|share/doc|share/man)/)?)?$' "$work/files")
    [ -z "$extra" ] || problem "holds what it should not: $(tr '\n' ' ' <<<"$extra")"
    return $((problems > 0))
}

if cpack --config "$build_dir/CPackConfig.cmake" -B "$work/cpack" >"$work/cpack.log" 2>&1; then pass
else fail "cpack: $(tail -3 "$work/cpack.log")"; fi
deb=$(ls "$work"/cpack/shadelab_*.deb 2>/dev/null | head -1)
if [ -z "$deb" ]; then
    fail "cpack wrote no shadelab_*.deb"
else
    [ "$(basename "$deb")" = "shadelab_$(dpkg-deb -f "$deb" Version)_$(dpkg --print-architecture).deb" ] && pass \
        || fail "package file name $(basename "$deb") is not Debian's NAME_VERSION_ARCH.deb"
    if check_package "$deb" >"$work/check.out"; then pass; else fail "$(cat "$work/check.out")"; fi
    # Stripped, as Debian ships programs.
    dpkg-deb -x "$deb" "$work/unpacked"
    file "$work/unpacked/usr/bin/shadelab" | grep -q ', stripped' && pass || fail "the packaged program is not stripped"
    [ "$(readelf -d "$work/unpacked/usr/bin/shadelab" | sed -n 's/.*(RUNPATH).*\[\(.*\)\]/\1/p')" = '$ORIGIN/../lib/shadelab' ] \
        && pass || fail "the packaged program's RUNPATH is not \$ORIGIN/../lib/shadelab"

    # Negative control: the same package without render's man page and without libosmesa6.
    dpkg-deb -R "$deb" "$work/doctored"
    rm "$work/doctored/usr/share/man/man1/shadelab-render.1.gz"
    sed -i 's/libosmesa6, //' "$work/doctored/DEBIAN/control"
    dpkg-deb --root-owner-group -b "$work/doctored" "$work/doctored.deb" >/dev/null
    if check_package "$work/doctored.deb" >"$work/doctored.out"; then
        fail "check_package accepted a package without shadelab-render.1.gz and libosmesa6"
    elif grep -q 'lacks /usr/share/man/man1/shadelab-render.1.gz' "$work/doctored.out" &&
         grep -q 'Depends lacks libosmesa6' "$work/doctored.out"; then pass
    else fail "check_package refused the doctored package for other reasons: $(cat "$work/doctored.out")"; fi
fi

verdict package
