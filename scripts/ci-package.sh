#!/usr/bin/env bash
# Builds the Debian package from a built tree (CPack, cmake/JointWearInstall.cmake)
# and checks it: its files, its dependencies (Debian runtime packages, resolvable
# by apt on this machine: a simulated install), and that the packaged CLI runs.
# Usage: scripts/ci-package.sh [BUILD_DIR]   (default: build)
set -euo pipefail
build=${1:-build}
fail() { echo "ci-package: FAILED: $*" >&2; exit 1; }
(cd "$build" && cpack -G DEB >/dev/null) || fail "cpack"
deb=$(ls -t "$build"/jointwear_*.deb | head -n 1)
[ -f "$deb" ] || fail "no .deb in $build"
echo "ci-package: $(basename "$deb") ($(du -h "$deb" | cut -f1))"
depends=$(dpkg-deb -f "$deb" Depends)
echo "ci-package: Depends: $depends"
for p in libqt6core6 libqt6sql6 libqt6sql6-sqlite libsqlite3-0; do
  grep -q "\b$p\b" <<<"$depends" || fail "Depends lacks $p"
done
contents=$(dpkg-deb -c "$deb")
for f in ./usr/bin/jointwear-cli ./usr/bin/jointwear ./usr/share/applications/jointwear.desktop \
         ./usr/share/mime/packages/jointwear.xml ./usr/share/jointwear/studies/rssp-reference.json; do
  grep -q " $f\$" <<<"$contents" || fail "the package lacks $f"
done
# Every dependency is a package apt knows and can install here.
apt-get install --simulate "$(realpath "$deb")" >/dev/null || fail "apt cannot resolve the package's dependencies"
root=$(mktemp -d /tmp/jw-deb.XXXXXX)
trap 'rm -rf "$root"' EXIT
dpkg-deb -x "$deb" "$root"
"$root/usr/bin/jointwear-cli" --version | grep -q '^jointwear-cli ' || fail "the packaged CLI does not run"
echo "ci-package: OK"
