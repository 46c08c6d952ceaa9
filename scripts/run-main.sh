#!/usr/bin/env bash
# The main job: the workbench on its default project when a display exists,
# otherwise a headless run of the default study that prints its result.
set -eu
cd "$(dirname "$0")/.."
if [ -n "${DISPLAY:-}" ] && xdpyinfo >/dev/null 2>&1; then
  exec build/bin/jointwear "$@"
fi
echo "No display: running the default study headless (jointwear-cli run-default)."
exec build/bin/jointwear-cli run-default
