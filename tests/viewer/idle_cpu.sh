#!/bin/sh
# Render on demand: an idle gridshadow-view uses (almost) no CPU, a --continuous one keeps a core
# busy. Runs both under one Xvfb and compares the CPU time they take over the same window
# (utime + stime from /proc/PID/stat). The second half shows the measurement can fail.
# usage: idle_cpu.sh VIEWER [SECONDS]
set -eu
viewer=$1 seconds=${2:-3}
exec xvfb-run -a -s "-screen 0 1280x720x24" sh -eu -c '
  viewer=$0 seconds=$1
  ticks() { awk "{print \$14 + \$15}" /proc/$1/stat; }
  # CPU ticks of a viewer over $seconds once it has started; $1 = idle|continuous.
  measure() {
    log=$(mktemp)
    if [ "$1" = continuous ]; then "$viewer" --size 640x360 --continuous > "$log" 2>&1 &
    else "$viewer" --size 640x360 > "$log" 2>&1 & fi
    pid=$!
    i=0
    until grep -q loaded "$log"; do
      sleep 0.2; i=$((i + 1))
      [ $i -lt 300 ] || { echo "viewer did not load:"; cat "$log"; kill $pid; exit 1; }
    done
    # Idle: wait until the first frames (shader compilation) are done, i.e. the CPU time stands
    # still for a second; give up after 60 s, which then fails below.
    if [ "$1" = idle ]; then
      prev=$(ticks $pid); i=0
      while sleep 1; now=$(ticks $pid); [ "$now" != "$prev" ] && [ $i -lt 60 ]; do prev=$now; i=$((i + 1)); done
    else
      sleep 2
    fi
    t0=$(ticks $pid); sleep "$seconds"; t1=$(ticks $pid)
    kill $pid; wait $pid 2>/dev/null || true
    rm -f "$log"
    echo $((t1 - t0))
  }
  hz=$(getconf CLK_TCK)
  idle=$(measure idle)
  busy=$(measure continuous)
  echo "CPU over ${seconds} s: idle $idle ticks, continuous $busy ticks (CLK_TCK $hz)"
  # At most 5 % of a core idle, at least 20 % when redrawing continuously.
  [ $((idle * 100)) -le $((seconds * hz * 5)) ] || { echo "FAIL: idle viewer used CPU"; exit 1; }
  [ $((busy * 100)) -ge $((seconds * hz * 20)) ] || { echo "FAIL: continuous viewer did not (measurement broken?)"; exit 1; }
  echo ok
' "$viewer" "$seconds"
