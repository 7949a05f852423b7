#!/usr/bin/env bash
# Real tile windows under Xvfb: npr-wall with four render-node windows, a mouse drag across
# tile 3's window with xdotool (real X events), which its node maps to the canvas and sends to
# the master; Ctrl-C; the master's stats must count the window's input and the saved document
# must hold the dots it painted.
set -euo pipefail
wall=$1 config=$2 session=$3 out=$4
rm -rf "$out"
mkdir -p "$out"
. "$(dirname "$0")/xvfb.sh"
xvfb_start "$out" 200 2000x1200

"$wall" --config "$config" --session "$session" --frames 100000 --out "$out/wall" --save "$out/doc" >"$out/wall.log" 2>&1 &
pid=$!
# Until the tile's window exists and the wall runs (generously: CI runs this under sanitizers).
wid=""
for _ in $(seq 1200); do
  wid=$(xdotool search --name "NPR wall: tile 3" 2>/dev/null | head -1 || true)
  [ -n "$wid" ] && grep -q "wall master: 4 tile" "$out/wall.log" && break
  kill -0 "$pid" 2>/dev/null || { echo "npr-wall exited early"; cat "$out/wall.log"; exit 1; }
  sleep 0.1
done
[ -n "$wid" ] || { echo "no tile window appeared"; cat "$out/wall.log"; exit 1; }
# No window manager places the windows: the master's own would cover the tiles' corner. Move
# the tile's window where nothing else is, on top.
xdotool windowmove "$wid" 1600 100
xdotool windowraise "$wid"
sleep 1
xdotool mousemove --window "$wid" 40 60 mousedown 1
for x in $(seq 40 10 300); do xdotool mousemove --window "$wid" "$x" 120; sleep 0.03; done
xdotool mouseup 1
sleep 1
kill -INT "$pid"
for _ in $(seq 600); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
wait "$pid" || true
pid=""
events=$(python3 -c "import json,sys; print(json.load(open('$out/wall/master-stats.json'))['input']['windowEvents'])")
count=$(grep -o '"primitiveCount": [0-9]*' "$out/doc/document.json" | head -1 | grep -o '[0-9]*$')
echo "window events at the master: $events; primitives after the drag: $count"
[ "$events" -gt 10 ] || { echo "the tile window's drag never reached the master"; cat "$out/wall.log"; exit 1; }
[ "$count" -gt 20 ] || { echo "the drag painted nothing"; cat "$out/wall.log"; exit 1; }
