#!/usr/bin/env bash
# `cmake --install` of a built tree into a scratch prefix, then the installed
# programs are run from there: the layout is the one the README gives, the
# desktop entry and MIME type are valid, and the installed CLI finds its
# bundled studies under PREFIX/share/jointwear (not in the source tree).
# Usage: scripts/check-install.sh BUILD_DIR   (a ctest: app_install_prefix)
set -euo pipefail
build=${1:?usage: check-install.sh BUILD_DIR}
prefix=$(mktemp -d /tmp/jw-install.XXXXXX)
trap 'rm -rf "$prefix"' EXIT
fail() { echo "check-install: FAILED: $*" >&2; exit 1; }

cmake --install "$build" --prefix "$prefix" >/dev/null
for f in bin/jointwear-cli share/jointwear/studies/rssp-reference.json \
         share/jointwear/studies/iftomm-spatial-slider-crank.json share/jointwear/sweeps/clearance-speed-contact.json \
         share/applications/jointwear.desktop share/mime/packages/jointwear.xml \
         share/icons/hicolor/scalable/apps/jointwear.svg; do
  [ -e "$prefix/$f" ] || fail "the install lacks $f"
done
if grep -q '^JW_BUILD_GUI:BOOL=ON' "$build/CMakeCache.txt"; then
  [ -x "$prefix/bin/jointwear" ] || fail "the install lacks bin/jointwear"
  "$prefix/bin/jointwear" --version | grep -q '^jointwear ' || fail "installed jointwear --version"
fi
if command -v desktop-file-validate >/dev/null; then
  desktop-file-validate "$prefix/share/applications/jointwear.desktop" || fail "desktop entry is not valid"
fi
if command -v update-mime-database >/dev/null; then
  update-mime-database "$prefix/share/mime"
  grep -q 'application/x-jointwear-project:\*\.jwdb' "$prefix/share/mime/globs" || fail "*.jwdb is not mapped to the MIME type"
fi
# The installed CLI, run from a folder with nothing of the source tree in it.
cd "$prefix"
"$prefix/bin/jointwear-cli" --version | grep -q '^jointwear-cli ' || fail "installed jointwear-cli --version"
"$prefix/bin/jointwear-cli" benchmark iftomm --out "$prefix/iftomm.csv" >/dev/null || fail "installed CLI: benchmark iftomm"
[ "$(wc -l < "$prefix/iftomm.csv")" -gt 500 ] || fail "installed CLI: the IFToMM series is short"
echo "check-install: OK ($(cd "$prefix" && find . -type f | wc -l) files under the prefix)"
