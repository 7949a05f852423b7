#!/usr/bin/env bash
# wall.swapSync in a real window under Xvfb (Mesa's GLX, which has no GLX_NV_swap_group):
# "hardware" stops the node at start naming the missing extension; "auto" falls back to the
# software barrier and says why. No master runs: the node's choice comes before it joins.
set -euo pipefail
node=$1 config=$2 out=$3
rm -rf "$out"
mkdir -p "$out"
. "$(dirname "$0")/xvfb.sh"
xvfb_start "$out" 300 800x600

for mode in hardware auto; do
  python3 -c "import json,sys; c=json.load(open('$config')); c['wall']['swapSync']='$mode'; json.dump(c, open('$out/$mode.json','w'))"
done

status=0
"$node" --config "$out/hardware.json" --tile 0 >"$out/hardware.log" 2>&1 || status=$?
cat "$out/hardware.log"
[ "$status" -eq 1 ] || { echo "hardware: expected exit 1, got $status"; exit 1; }
grep -q 'wall.swapSync is "hardware" but tile 0 has no hardware swap group: the OpenGL driver does not offer GLX_NV_swap_group' \
  "$out/hardware.log" || { echo "hardware: the reason is missing"; exit 1; }

"$node" --config "$out/auto.json" --tile 0 >"$out/auto.log" 2>&1 &
pid=$!
for _ in $(seq 300); do
  grep -q "swap sync: software" "$out/auto.log" && break
  kill -0 "$pid" 2>/dev/null || { echo "auto: the node exited"; cat "$out/auto.log"; exit 1; }
  sleep 0.1
done
kill -TERM "$pid"; wait "$pid" || true; pid=""
cat "$out/auto.log"
grep -q "swap sync: software (READY/SWAP over the network); no hardware swap group: the OpenGL driver does not offer GLX_NV_swap_group" \
  "$out/auto.log" || { echo "auto: no fallback said"; exit 1; }
echo "swap sync under Xvfb: hardware refused with its reason, auto fell back to software"
