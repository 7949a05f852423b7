#!/usr/bin/env bash
# A real window under Xvfb: npr-master in desktop mode, a mouse drag across it with xdotool
# (real X events), B three times (the buffers shown in turn, up to orientation), Escape, and the
# saved document must hold the primitives the drag created.
set -euo pipefail
master=$1 config=$2 out=$3
rm -rf "$out"
mkdir -p "$out"
. "$(dirname "$0")/xvfb.sh"
xvfb_start "$out" 0 1600x1200

"$master" --config "$config" --save "$out/doc" >"$out/master.log" 2>&1 &
pid=$!
# Wait (generously: CI runs this beside other tests, under the sanitizers) until the window
# exists and the canvas is ready for input, which the master logs with its key list.
wid=""
for _ in $(seq 1200); do
  wid=$(xdotool search --name "NPR canvas" 2>/dev/null | head -1 || true)
  [ -n "$wid" ] && grep -q "Desktop keys" "$out/master.log" && break
  kill -0 "$pid" 2>/dev/null || { echo "npr-master exited early"; cat "$out/master.log"; exit 1; }
  sleep 0.1
done
[ -n "$wid" ] || { echo "no window appeared"; cat "$out/master.log"; exit 1; }
grep -q "Desktop keys" "$out/master.log" || { echo "the canvas never became ready"; cat "$out/master.log"; exit 1; }
sleep 0.5
xdotool mousemove --window "$wid" 100 300 mousedown 1
for x in $(seq 100 25 1200); do xdotool mousemove --window "$wid" "$x" 300; sleep 0.02; done
xdotool mouseup 1
sleep 0.3
for _ in 1 2 3; do xdotool key --window "$wid" b; sleep 0.3; done
xdotool key --window "$wid" Escape
for _ in $(seq 600); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
wait "$pid" || { echo "npr-master failed"; cat "$out/master.log"; exit 1; }
pid=""
count=$(grep -o '"primitiveCount": [0-9]*' "$out/doc/document.json" | head -1 | grep -o '[0-9]*$')
echo "primitives after the drag: $count"
grep -q "window 1400x1050" "$out/master.log" || { echo "no real window was opened"; cat "$out/master.log"; exit 1; }
[ "$count" -gt 100 ] || { echo "the drag painted nothing"; cat "$out/master.log"; exit 1; }
grep -q "showing the orientation buffer of the active layer" "$out/master.log" ||
  { echo "B did not show the buffers"; cat "$out/master.log"; exit 1; }
