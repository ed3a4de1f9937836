#!/usr/bin/env bash
# The Debian package, end to end on this machine: builds it with CPack from the build tree, installs
# it with apt, runs the installed `motionstyle stylize` and `motionstyle-studio --screenshot` from
# /usr (their results must equal the build tree's, byte for byte), checks the desktop entry, the clip
# types, the icon and the man pages, runs lintian, then removes the package and checks that nothing
# of it is left.
#
# usage: test_install.sh BUILD_DIR CLIP
# Needs root or password-less sudo, apt, and an X display (ctest runs under .ci/with-xvfb). Exits 77
# (skipped) where those are missing. A package left installed by an earlier, killed run is removed.
set -euo pipefail

build=$(cd "$1" && pwd)
clip=$2
fail() { echo "FAIL: $*" >&2; exit 1; }
skip() { echo "SKIP: $*" >&2; exit 77; }

SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  sudo -n true 2>/dev/null || skip "needs root or password-less sudo to install a package"
  SUDO="sudo -n"
fi
for tool in apt-get dpkg-deb dpkg-shlibdeps cpack desktop-file-validate lintian gio; do
  command -v "$tool" >/dev/null || skip "$tool is not installed (.ci/install-deps installs it)"
done
[ -n "${DISPLAY:-}" ] || skip "no X display for the studio's screenshot (run under .ci/with-xvfb)"
[ -f "$clip" ] || skip "$clip is missing (Debian's assimp-testmodels)"

work=$(mktemp -d /tmp/motionstyle-install.XXXXXX)
package_status() { dpkg-query -W -f='${Status}' motionstyle 2>/dev/null || true; }
remove_package() {
  if [ "$(package_status)" = "install ok installed" ]; then
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get remove -y -q motionstyle >"$work/remove.log" 2>&1 || true
  fi
}
trap 'remove_package; rm -rf "$work"' EXIT
if [ "$(package_status)" = "install ok installed" ]; then
  echo "note: removing the motionstyle package left installed before this test"
  remove_package
fi

echo "== package"
cpack --config "$build/CPackConfig.cmake" -G DEB -B "$work/package" >"$work/cpack.log" 2>&1 \
  || { cat "$work/cpack.log"; fail "cpack failed"; }
debs=("$work"/package/motionstyle_*.deb)
[ ${#debs[@]} -eq 1 ] && [ -f "${debs[0]}" ] || fail "cpack made no single motionstyle_*.deb"
deb=${debs[0]}
depends=$(dpkg-deb -f "$deb" Depends)
echo "Depends: $depends"
for lib in libtorch libqt6widgets6 libvtk9.1 libassimp5 libc6; do # computed by dpkg-shlibdeps
  [[ "$depends" == *"$lib"* ]] || fail "Depends lacks $lib: $depends"
done

echo "== lintian"
lintian_rc=0
lintian --fail-on error,warning "$deb" >"$work/lintian.txt" 2>&1 || lintian_rc=$?
grep -v '^running with root' "$work/lintian.txt" || true
[ "$lintian_rc" -eq 0 ] || fail "lintian reports errors or warnings (README.md, 'Installing', explains the accepted ones)"

echo "== apt install"
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends "$deb" >"$work/install.log" 2>&1 \
  || { cat "$work/install.log"; fail "apt-get install failed"; }
mapfile -t files < <(dpkg -L motionstyle | while read -r f; do [ -f "$f" ] && echo "$f"; done)
echo "installed ${#files[@]} files"
for f in /usr/bin/motionstyle /usr/bin/motionstyle-studio /usr/libexec/motionstyle/motionstyle-model \
         /usr/share/motionstyle/models/ae.msm /usr/share/applications/motionstyle-studio.desktop \
         /usr/share/mime/packages/motionstyle.xml /usr/share/icons/hicolor/48x48/apps/motionstyle-studio.png \
         /usr/share/icons/hicolor/scalable/apps/motionstyle-studio.svg /usr/share/doc/motionstyle/copyright \
         /usr/share/motionstyle/slurm/stylize-array.sbatch \
         /usr/share/motionstyle/blender/motionstyle_blender.zip /usr/share/motionstyle/blender/import_motionstyle.py \
         /usr/share/man/man1/motionstyle.1.gz /usr/share/man/man1/motionstyle-studio.1.gz; do
  [ -f "$f" ] || fail "$f was not installed"
done
grep -q "CC BY-NC 4.0" /usr/share/doc/motionstyle/copyright || fail "the copyright file lacks the models' licence"
for model in "$build"/share/motionstyle/models/*.msm; do
  cmp -s "$model" "/usr/share/motionstyle/models/$(basename "$model")" || fail "installed $(basename "$model") differs"
done

echo "== installed programs"
# From a folder of their own, with nothing of the build tree in the environment.
cd "$work"
run() { env -i HOME="$work" PATH=/usr/bin:/bin DISPLAY="$DISPLAY" XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-$work}" "$@"; }
version=$("$build/bin/motionstyle" --version)
[ "$(run /usr/bin/motionstyle --version)" = "$version" ] || fail "installed motionstyle --version differs"
[ "$(run /usr/bin/motionstyle-studio --version)" = "$(run "$build/bin/motionstyle-studio" --version)" ] \
  || fail "installed motionstyle-studio --version differs"
stylize=(stylize "$clip" --label elderly --samples 2 --seed 3 --threads 1)
run motionstyle "${stylize[@]}" -o "$work/installed" >"$work/stylize.log" 2>&1 \
  || { cat "$work/stylize.log"; fail "installed motionstyle stylize failed"; }
run "$build/bin/motionstyle" "${stylize[@]}" -o "$work/built" >/dev/null 2>&1 || fail "build-tree stylize failed"
[ "$(ls "$work/installed")" = "$(ls "$work/built")" ] && [ -n "$(ls "$work/installed")" ] \
  || fail "installed stylize wrote $(ls "$work/installed"), the build tree $(ls "$work/built")"
for f in "$work"/built/*; do
  cmp "$f" "$work/installed/$(basename "$f")" || fail "installed stylize's $(basename "$f") differs"
done
echo "stylize: $(ls "$work/installed" | tr '\n' ' ')"
shot=(--content "$clip" --label elderly --samples 2 --seed 3 --frame 60 --size 800x450)
run motionstyle-studio "${shot[@]}" --screenshot "$work/installed.png" >"$work/studio.log" 2>&1 \
  || { cat "$work/studio.log"; fail "installed motionstyle-studio --screenshot failed"; }
kind=$(file -b "$work/installed.png")
[[ "$kind" == "PNG image data, 800 x 450"* ]] || fail "the screenshot is not an 800x450 PNG: $kind"
run "$build/bin/motionstyle-studio" "${shot[@]}" --screenshot "$work/built.png" >/dev/null 2>&1 \
  || fail "build-tree screenshot failed"
cmp "$work/built.png" "$work/installed.png" || fail "the installed studio's screenshot differs from the build tree's"

echo "== desktop integration"
desktop-file-validate /usr/share/applications/motionstyle-studio.desktop || fail "desktop-file-validate"
cp "$clip" "$work/walk.bvh"
type=$(gio info -a standard::content-type "$work/walk.bvh" | sed -n 's/.*standard::content-type: //p')
[ "$type" = "application/x-bvh" ] || fail "a .bvh file is '$type', not application/x-bvh (mime database)"
for t in application/x-bvh application/vnd.autodesk.fbx model/gltf+json model/gltf-binary; do
  handlers=$(gio mime "$t")
  default=$(sed -n 's/^Default application for .*: //p' <<<"$handlers")
  [ "$default" = "motionstyle-studio.desktop" ] || fail "the studio is not what opens $t: $handlers"
done
manual=$(zcat /usr/share/man/man1/motionstyle.1.gz)
[[ "$manual" == *"motionstyle stylize"* ]] || fail "the motionstyle man page lacks stylize"

echo "== apt remove"
DEBIAN_FRONTEND=noninteractive $SUDO apt-get remove -y -q motionstyle >"$work/remove.log" 2>&1 \
  || { cat "$work/remove.log"; fail "apt-get remove failed"; }
status=$(package_status)
[ -z "$status" ] || [ "$status" = "unknown ok not-installed" ] || fail "dpkg still lists motionstyle: $status"
for f in "${files[@]}"; do
  [ ! -e "$f" ] || fail "$f is left after apt remove"
done
[ ! -e /usr/share/motionstyle ] && [ ! -e /usr/libexec/motionstyle ] || fail "a motionstyle folder is left"
type=$(gio info -a standard::content-type "$work/walk.bvh" | sed -n 's/.*standard::content-type: //p')
[ "$type" != "application/x-bvh" ] || fail "application/x-bvh is still registered after removal"
echo "PASS: packaged, installed, run from /usr and removed cleanly"
