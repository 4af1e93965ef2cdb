#!/usr/bin/env bash
# afmd replaying the committed log data/logs/office-3.lcmlog through LCM's
# file:// provider (deterministic: back-pressure, no drops, stops at the
# log's end): the map it writes equals, byte for byte, what afm-map computes
# offline from the OctoMap it snapshots; the log itself regenerates byte
# for byte; and a second afmd restores the snapshot.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
bin=${AFM_BUILD:-build}/bin
log=$root/data/logs/office-3.lcmlog
model=$root/data/models/default.afm
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT

"$bin/afmd" --help | grep "usage: afmd" >/dev/null
"$bin/afmctl" --help | grep "usage: afmctl" >/dev/null
set +e
"$bin/afmd" >/dev/null 2>&1; [ $? -eq 2 ] || { echo "afmd without --model should exit 2"; exit 1; }
"$bin/afmd" --model "$model" --scan-queue 0 >/dev/null 2>&1; [ $? -eq 2 ] || { echo "a bad setting should exit 2"; exit 1; }
"$bin/afmd" --model "$model" --social-cost bogus >/dev/null 2>&1; [ $? -eq 2 ] || { echo "a bad --social-cost should exit 2"; exit 1; }
msg=$("$bin/afmd" --model "$model" --scan-queue 2.5 2>&1); rc=$?
[ $rc -eq 2 ] && echo "$msg" | grep -q "scan-queue needs a whole number in \[1, 10000\], got '2.5'" || { echo "a fractional count should exit 2 naming it: $rc $msg"; exit 1; }
msg=$("$bin/afmd" --model "$model" --surface-margin 9 2>&1); rc=$?
[ $rc -eq 2 ] && echo "$msg" | grep -q "surface-margin needs a whole number in \[0, 8\]" || { echo "a bad --surface-margin should exit 2 naming it: $rc $msg"; exit 1; }
printf 'model = %s\nbogus = 1\n' "$model" > "$tmp/bad.conf"
msg=$("$bin/afmd" --config "$tmp/bad.conf" 2>&1); rc=$?
set -e
[ $rc -eq 2 ] || { echo "a bad config file should exit 2, got $rc"; exit 1; }
echo "$msg" | grep -q "bad.conf:2: unknown setting 'bogus'" || { echo "error should name file and line: $msg"; exit 1; }

# The committed log is what afmctl synth-log makes today.
"$bin/afmctl" -q synth-log --kind office --seed 3 --size 4.5 --stops 5 --out "$tmp/regen.lcmlog"
cmp "$log" "$tmp/regen.lcmlog" || { echo "data/logs/office-3.lcmlog no longer regenerates byte for byte"; exit 1; }

# Deterministic replay, settings from a config file.
printf 'model = %s\nstate-dir = %s\nwrite-map = %s\nquiet = true\n' "$model" "$tmp/state" "$tmp/live" > "$tmp/afmd.conf"
"$bin/afmd" --config "$tmp/afmd.conf" --lcm-url "file://$log?speed=0"
[ -s "$tmp/state/map.ot" ] || { echo "no snapshot after the replay"; exit 1; }
"$bin/afm-map" -q --bounds-quantum 1 -m "$model" -o "$tmp/offline" --no-pictures "$tmp/state/map.ot"
for f in sitting-relaxing.grid sitting-working.grid standing-working.grid skeletons.json; do
  cmp "$tmp/live/$f" "$tmp/offline/$f" || { echo "afmd's $f differs from afm-map's on the same points"; exit 1; }
done
grep -q '"name": "sitting-working"' "$tmp/live/skeletons.json"

# A second run restores the snapshot and integrates the log again on top of
# it; its map still equals afm-map's on its new snapshot.
"$bin/afmd" --config "$tmp/afmd.conf" --lcm-url "file://$log?speed=0" 2> "$tmp/second.log" || { cat "$tmp/second.log"; exit 1; }
"$bin/afm-map" -q --bounds-quantum 1 -m "$model" -o "$tmp/offline2" --no-pictures "$tmp/state/map.ot"
cmp "$tmp/live/sitting-working.grid" "$tmp/offline2/sitting-working.grid"
echo "replay: afmd's map equals afm-map's on its snapshot"
