# Sourced by the real-window tests: an Xvfb display of its own for this test (its number from
# the process id and a per-test offset), stopped with everything else on exit.
# Usage: xvfb_start OUT_DIR OFFSET SIZE; then run programs; track one in $pid to be killed.
pid=""
xvfb_start() {
  local out=$1 offset=$2 size=$3
  display=":$((100 + ($$ + offset) % 400))"
  Xvfb "$display" -screen 0 "${size}x24" -nolisten tcp >"$out/xvfb.log" 2>&1 &
  xvfb=$!
  trap 'if [ -n "$pid" ]; then kill "$pid" 2>/dev/null; fi; kill "$xvfb" 2>/dev/null; true' EXIT
  export DISPLAY=$display
  for _ in $(seq 50); do xdotool getdisplaygeometry >/dev/null 2>&1 && break; sleep 0.1; done
}
