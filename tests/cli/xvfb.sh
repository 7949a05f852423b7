# Sourced by the real-window tests: an Xvfb display of its own for this test, stopped with
# everything else on exit. Xvfb picks a free display number itself (-displayfd) and writes it
# once it accepts connections, so two tests never collide and no window starts too early.
# Usage: xvfb_start OUT_DIR OFFSET SIZE (OFFSET is unused, kept for the callers); then run
# programs; track one in $pid to be killed.
pid=""
xvfb_start() {
  local out=$1 size=$3
  rm -f "$out/xvfb.display"
  Xvfb -displayfd 3 -screen 0 "${size}x24" -nolisten tcp 3>"$out/xvfb.display" >"$out/xvfb.log" 2>&1 &
  xvfb=$!
  trap 'if [ -n "$pid" ]; then kill "$pid" 2>/dev/null; fi; kill "$xvfb" 2>/dev/null; true' EXIT
  for _ in $(seq 200); do [ -s "$out/xvfb.display" ] && break; sleep 0.05; done
  if [ ! -s "$out/xvfb.display" ]; then echo "Xvfb did not start:"; cat "$out/xvfb.log"; exit 1; fi
  export DISPLAY=":$(head -1 "$out/xvfb.display" | tr -d '[:space:]')"
  for _ in $(seq 100); do xdotool getdisplaygeometry >/dev/null 2>&1 && return 0; sleep 0.1; done
  echo "Xvfb display $DISPLAY does not answer"; exit 1
}
