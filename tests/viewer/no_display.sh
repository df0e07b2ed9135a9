#!/bin/sh
# Without a display gridshadow-view says so in one line on stderr, points at gridshadow-render
# and exits with status 1: once with DISPLAY unset, once with a DISPLAY nobody serves.
# usage: no_display.sh VIEWER
viewer=$1
fail() { echo "FAIL: $*"; exit 1; }
check() {
  label=$1; shift
  out=$("$@" --frames 1 2>&1 >/dev/null)
  status=$?
  printf '%s: status %s, stderr: %s\n' "$label" "$status" "$out"
  [ "$status" -eq 1 ] || fail "$label: exit status $status, expected 1"
  [ "$(printf '%s\n' "$out" | wc -l)" -eq 1 ] || fail "$label: expected one line on stderr"
  printf '%s' "$out" | grep -q gridshadow-render || fail "$label: does not mention gridshadow-render"
  [ -z "$("$@" --frames 1 2>/dev/null)" ] || fail "$label: printed on stdout"
}
check "DISPLAY unset" env -u DISPLAY -u WAYLAND_DISPLAY "$viewer"
check "DISPLAY unserved" env -u WAYLAND_DISPLAY DISPLAY=:4711 "$viewer"
echo "ok"
