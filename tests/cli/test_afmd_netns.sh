#!/usr/bin/env bash
# The real afmd over udpm:// inside a private network namespace
# (tests/cli/netns.sh; skipped where namespaces are not permitted): the
# committed log played by Debian's lcm-logplayer, then a status, a path, a
# human detection and an object search asked with afmctl, each answered; a
# clean stop on SIGTERM; then SIGKILL while snapshots are being written,
# again and again, and every restart loads a map.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
bin=${AFM_BUILD:-build}/bin
case $bin in /*) ;; *) bin=$root/$bin ;; esac
log=$root/data/logs/office-3.lcmlog
model=$root/data/models/default.afm
command -v lcm-logplayer >/dev/null || { echo "lcm-logplayer not installed (liblcm-bin)"; exit 77; }

if [ "${AFM_NETNS:-}" != 1 ]; then
  exec "$here/netns.sh" bash "$0" "$@"
fi

tmp=$(mktemp -d)
pid=
cleanup() { [ -n "$pid" ] && kill -9 "$pid" 2>/dev/null; rm -rf "$tmp"; }
trap cleanup EXIT
url='udpm://239.255.76.67:7667?ttl=0'
ctl() { "$bin/afmctl" --url "$url" "$@"; }

# Where the robot stood (free floor) in the logged room.
stops=$("$bin/afmctl" synth-log --kind office --seed 3 --size 4.5 --stops 5 --out "$tmp/same.lcmlog" | sed -n 's/^camera stops: //p')
start=$(echo "$stops" | awk '{print $1}'); goal=$(echo "$stops" | awk '{print $NF}')

"$bin/afmd" --model "$model" --lcm-url "$url" --state-dir "$tmp/state" --publish-period 1 --robot-radius 0.1 \
  > "$tmp/afmd.log" 2>&1 &
pid=$!
ctl status -t 10 | grep -q "^state no-map"
lcm-logplayer --lcm-url="$url" --speed=2 "$log"
ctl wait --scans 5 -t 900 # minutes under SAN=1
ctl plan --start "$start" --goal "$goal" --png "$tmp/plan.png" | tee "$tmp/plan.txt"
grep -q "status 0" "$tmp/plan.txt"
[ -s "$tmp/plan.png" ]
set +e
ctl plan --start -50,-50 --goal "$goal" > "$tmp/outside.txt"; rc=$?
set -e
[ $rc -eq 1 ] && grep -q "status 3 (start is outside the map)" "$tmp/outside.txt" || { cat "$tmp/outside.txt"; exit 1; }
ctl search --start "$start" --png "$tmp/search.png" | tee "$tmp/search.txt"
grep -Eq "status (0|14)" "$tmp/search.txt"
ctl status | tee "$tmp/status.txt"
grep -q "^state ready" "$tmp/status.txt"
grep -q "scans: 5 received" "$tmp/status.txt"

kill -TERM "$pid"; rc=0; wait "$pid" || rc=$?; pid=
[ $rc -eq 0 ] || { echo "afmd exited $rc on SIGTERM"; tail -n 40 "$tmp/afmd.log"; exit 1; }
# The last snapshot is the stopping one, or a periodic one when nothing
# changed since (a slow build, e.g. SAN=1, passes the 30 s period).
grep -Eq "snapshot \((stopping|periodic)\)" "$tmp/afmd.log" || { echo "no snapshot written"; tail "$tmp/afmd.log"; exit 1; }
grep -q "stopped:" "$tmp/afmd.log"
cp "$tmp/state/map.ot" "$tmp/good.ot"

# SIGKILL at random moments while snapshots are written every 0.1 s; the
# map must load after each.
for i in 1 2 3 4 5; do
  "$bin/afmd" --model "$model" --lcm-url "$url" --state-dir "$tmp/state" --snapshot-period 0.1 \
    > "$tmp/kill$i.log" 2>&1 &
  pid=$!
  ctl wait --scans 0 -t 300 -q || { cat "$tmp/kill$i.log"; exit 1; } # restoring takes a while under SAN
  lcm-logplayer --lcm-url="$url" --speed=8 "$log" &
  sleep "0.$((RANDOM % 9 + 1))"
  kill -9 "$pid"; wait "$pid" 2>/dev/null || true; pid=
  wait || true
  grep -q "restored" "$tmp/kill$i.log" || { echo "run $i did not restore the snapshot"; cat "$tmp/kill$i.log"; exit 1; }
done
"$bin/afmd" --model "$model" --lcm-url "$url" --state-dir "$tmp/state" > "$tmp/last.log" 2>&1 &
pid=$!
ctl wait --scans 0 -t 300 -q || { cat "$tmp/last.log"; exit 1; }
kill -TERM "$pid"; rc=0; wait "$pid" || rc=$?; pid=
[ $rc -eq 0 ] || { echo "afmd exited $rc on SIGTERM"; tail -n 40 "$tmp/last.log"; exit 1; }
grep -q "restored" "$tmp/last.log"
echo "afmd over udpm: answered, stopped cleanly, survived 5 SIGKILLs"
