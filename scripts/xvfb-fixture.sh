#!/usr/bin/env bash
# CTest fixture: start or stop the Xvfb server the GUI tests draw on.
# Usage: xvfb-fixture.sh start|stop DISPLAY
set -eu
cmd=$1
display=${2:-:87}
pidfile=/tmp/jointwear-xvfb-${display#:}.pid
case "$cmd" in
  start)
    if [ -f "$pidfile" ] && kill -0 "$(cat "$pidfile")" 2>/dev/null; then exit 0; fi
    rm -f "/tmp/.X${display#:}-lock"
    Xvfb "$display" -screen 0 1600x1000x24 -nolisten tcp >/tmp/jointwear-xvfb.log 2>&1 &
    echo $! >"$pidfile"
    for _ in $(seq 1 50); do
      [ -e "/tmp/.X11-unix/X${display#:}" ] && exit 0
      sleep 0.1
    done
    echo "xvfb-fixture: Xvfb did not start on $display (see /tmp/jointwear-xvfb.log)" >&2
    exit 1
    ;;
  stop)
    if [ -f "$pidfile" ]; then kill "$(cat "$pidfile")" 2>/dev/null || true; rm -f "$pidfile"; fi
    ;;
  *) echo "usage: $0 start|stop DISPLAY" >&2; exit 2 ;;
esac
