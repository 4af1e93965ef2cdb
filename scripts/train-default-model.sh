#!/usr/bin/env bash
# make model: trains afm's default model reproducibly. Generates the fixed
# benchmark set of 24 synthetic rooms (afm-synth --benchmark: 6 offices,
# living rooms, workshops and kitchens, seeds 0-5), then trains every
# affordance with the learner that won on held-out rooms (see docs/results.md)
# and writes data/models/default.afm.
set -euo pipefail
BUILD=${BUILD:-build}
LEARNER=${LEARNER:-ssvm}
FEATURES=${FEATURES:-choose}
rooms=$BUILD/rooms
out=${OUT:-data/models/default.afm}
mkdir -p "$(dirname "$out")"
if [ ! -f "$rooms/workshop-05/labels.json" ]; then
  echo "== afm-synth --benchmark $rooms"
  "$BUILD/bin/afm-synth" -q --benchmark "$rooms"
fi
args=(--learner "$LEARNER" --features "$FEATURES")
[ "$LEARNER" = ssvm ] && args+=(--ssvm-init logreg-f1 --iterations 20)
echo "== afm-train ${args[*]}"
"$BUILD/bin/afm-train" "${args[@]}" -o "$out" $(ls -d "$rooms"/*/ | sed 's:/$::')
echo "wrote $out"
