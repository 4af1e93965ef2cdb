#!/usr/bin/env bash
# afmd under faults (issue #17 item 5). make test runs the short version;
# make faults the long one (FAULT_KILLS=100):
#   1. SIGKILL at random moments: afmd replays logs of three rooms in turn
#      in real time, snapshotting every 100 ms, and is killed FAULT_KILLS times
#      (default 5), during integration, snapshots and its own start; every
#      restart must restore the last snapshot or find none, never refuse one;
#      a last clean run restores it and afm-map reads what it leaves.
#   2. A full disk at snapshot time (a tmpfs too small for a second copy, in
#      a private mount namespace; skipped where none can be made): a clear
#      error naming the file and ENOSPC, the previous snapshot byte for byte,
#      no temporary left, afmd exits 0 having run to the log's end.
#   3. A corrupt snapshot at start: refused, named, moved aside unchanged;
#      afmd starts without it. (Truncated snapshots and the second SIGINT:
#      tests/daemon/test_daemon.cpp.)
# All over LCM's file:// provider: no network.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
bin=${AFM_BUILD:-build}/bin
case $bin in /*) ;; *) bin=$root/$bin ;; esac
log=$root/data/logs/office-3.lcmlog
model=$root/data/models/default.afm
kills=${FAULT_KILLS:-5}
tmp=$(mktemp -d)
pid=
cleanup() { [ -n "$pid" ] && kill -9 "$pid" 2>/dev/null; rm -rf "$tmp"; }
trap cleanup EXIT
state=$tmp/state
afmd() { "$bin/afmd" --model "$model" --state-dir "$state" --snapshot-period 0.1 "$@"; }

if [ "${AFM_FAULTS_STAGE:-}" != full-disk ]; then
  # Scans of other rooms for stages 3 and 2: short (under SAN=1 a replay of
  # the whole log takes minutes), and new to the map, so afmd snapshots.
  "$bin/afmctl" -q synth-log --kind office --seed 4 --size 4.5 --stops 2 --out "$tmp/other.lcmlog" >/dev/null
  "$bin/afmctl" -q synth-log --kind office --seed 5 --size 4.5 --stops 2 --out "$tmp/third.lcmlog" >/dev/null
  # --- 1. SIGKILLs ---------------------------------------------------------
  # The runs replay three rooms in turn, so that every run changes the map
  # and snapshots after each scan it integrates (the same log again would
  # change nothing, and afmd snapshots only a changed map). Under SAN=1 a
  # scan takes seconds: the kills then land earlier in the work.
  walks=("$log" "$tmp/walk-b.lcmlog" "$tmp/walk-c.lcmlog")
  "$bin/afmctl" -q synth-log --kind office --seed 6 --size 4.5 --stops 5 --out "${walks[1]}" >/dev/null
  "$bin/afmctl" -q synth-log --kind living --seed 6 --size 4.5 --stops 5 --out "${walks[2]}" >/dev/null
  span_ms=${FAULT_SPAN_MS:-4000}
  with_snapshot=0 mid_snapshot=0
  RANDOM=${FAULT_SEED:-17}
  for i in $(seq 1 "$kills"); do
    afmd --lcm-url "file://${walks[i % 3]}?speed=1" 2> "$tmp/run-$i.log" &
    pid=$!
    sleep "$(awk -v r=$((RANDOM % span_ms + 1)) 'BEGIN { printf "%.3f", r / 1000 }')"
    kill -9 "$pid" 2>/dev/null || true
    wait "$pid" 2>/dev/null || true
    pid=
    if grep -q "snapshot refused" "$tmp/run-$i.log"; then
      echo "kill $i: the restart refused the snapshot a SIGKILL left:"; cat "$tmp/run-$i.log"; exit 1
    fi
    [ -e "$state/map.ot" ] && with_snapshot=$((with_snapshot + 1))
    # A kill in the middle of a snapshot leaves its temporary behind.
    compgen -G "$state/map.ot.tmp.*" >/dev/null && mid_snapshot=$((mid_snapshot + 1))
  done
  had=0; [ -e "$state/map.ot" ] && had=1
  afmd --lcm-url "file://$log?speed=0" 2> "$tmp/clean.log" || { cat "$tmp/clean.log"; exit 1; }
  if grep -q "snapshot refused" "$tmp/clean.log"; then cat "$tmp/clean.log"; exit 1; fi
  if [ "$had" = 1 ] && ! grep -q "restored $state/map.ot" "$tmp/clean.log"; then
    echo "the snapshot the kills left was not restored:"; cat "$tmp/clean.log"; exit 1
  fi
  if ls "$state"/map.ot.tmp.* >/dev/null 2>&1; then echo "temporaries left behind: $(ls "$state")"; exit 1; fi
  "$bin/afm-map" -q --bounds-quantum 1 -m "$model" -o "$tmp/map" --no-pictures "$state/map.ot"
  [ -s "$tmp/map/sitting-working.grid" ]
  echo "kills: $kills SIGKILLs ($mid_snapshot in the middle of a snapshot, $with_snapshot with one on disk after them), every restart restored it or had none"

  # --- 3. a corrupt snapshot -------------------------------------------------
  printf '# Octomap OcTree file\nid OcTree\nsize 99\nres 0.05\ndata\n garbage' > "$state/map.ot"
  cp "$state/map.ot" "$tmp/corrupt.ot"
  afmd --lcm-url "file://$tmp/other.lcmlog?speed=0" 2> "$tmp/corrupt.log" || { echo "afmd did not start past a corrupt snapshot:"; cat "$tmp/corrupt.log"; exit 1; }
  grep -q "snapshot refused: $state/map.ot" "$tmp/corrupt.log" || { echo "no error naming the file:"; cat "$tmp/corrupt.log"; exit 1; }
  aside=$(ls "$state"/map.ot.refused.*)
  cmp "$aside" "$tmp/corrupt.ot" || { echo "the refused snapshot was changed"; exit 1; }
  grep -q "moved to $aside" "$tmp/corrupt.log"
  [ -s "$state/map.ot" ] || { echo "no new snapshot after starting without the corrupt one"; exit 1; }
  echo "corrupt: refused, moved to $(basename "$aside"), a new snapshot written"

  # --- 2. a full disk, in a private mount namespace --------------------------
  cp "$state/map.ot" "$tmp/good.ot"
  if [ "$(id -u)" = 0 ]; then ns=(unshare -m); else ns=(unshare -rm); fi
  if ! "${ns[@]}" true 2>/dev/null; then echo "full disk: skipped (no mount namespace here)"; exit 0; fi
  AFM_FAULTS_STAGE=full-disk FAULT_TMP=$tmp "${ns[@]}" bash "$0"
  exit $?
fi

# --- 2, inside the mount namespace ----------------------------------------
rm -rf "$tmp"; tmp=$FAULT_TMP; trap - EXIT
state=$tmp/full
mkdir -p "$state"
size=$(stat -c %s "$tmp/good.ot")
mount -t tmpfs -o size=$((size * 3 / 2 + 65536)) afm-faults "$state" || { echo "full disk: skipped (cannot mount a tmpfs)"; exit 0; }
cp "$tmp/good.ot" "$state/map.ot"
dd if=/dev/zero of="$state/filler" bs=4096 2>/dev/null || true # fill what is left
afmd --lcm-url "file://$tmp/third.lcmlog?speed=0" 2> "$tmp/full.log" || { echo "afmd failed on a full disk:"; cat "$tmp/full.log"; exit 1; }
grep -q "snapshot failed: $state/map.ot: write error: No space left on device" "$tmp/full.log" || {
  echo "no clear error for the full disk:"; cat "$tmp/full.log"; exit 1; }
grep -q "stopped: [1-9][0-9]* scans integrated" "$tmp/full.log" || { echo "afmd did not run to the log's end:"; cat "$tmp/full.log"; exit 1; }
cmp "$state/map.ot" "$tmp/good.ot" || { echo "the previous snapshot changed on a full disk"; exit 1; }
if ls "$state"/map.ot.tmp.* >/dev/null 2>&1; then echo "a temporary was left on the full disk"; exit 1; fi
umount "$state"
echo "full disk: the snapshot failed with ENOSPC named, the previous one kept, afmd ran on"
