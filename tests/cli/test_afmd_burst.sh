#!/usr/bin/env bash
# A burst of requests over udpm:// inside a private network namespace
# (tests/cli/netns.sh; skipped where namespaces are not permitted): afmd
# takes the committed log, then `afmctl burst` publishes 10x afmd's
# request queue (320) plan requests at once and every one must get exactly
# one reply, OK or STATUS_BUSY; then 1 000 (31x), some of which must be
# refused busy. One daemon for both: under SAN=1 its map takes minutes.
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
stops=$("$bin/afmctl" synth-log --kind office --seed 3 --size 4.5 --stops 5 --out "$tmp/same.lcmlog" | sed -n 's/^camera stops: //p')
start=$(echo "$stops" | awk '{print $1}'); goal=$(echo "$stops" | awk '{print $NF}')

"$bin/afmd" --model "$model" --lcm-url "$url" --state-dir "$tmp/state" --publish-period 1 --robot-radius 0.1 \
  > "$tmp/afmd.log" 2>&1 &
pid=$!
ctl status -t 10 > /dev/null
lcm-logplayer --lcm-url="$url" --speed=4 "$log"
ctl wait --scans 5 -t 900 -q

ctl burst --count 320 --start "$start" --goal "$goal" -t 120 | tee "$tmp/burst.txt" || true
ctl burst --count 1000 --start "$start" --goal "$goal" -t 120 | tee "$tmp/burst1000.txt" || true
ctl status | tee "$tmp/status.txt"
grep -q "320 answered" "$tmp/burst.txt"
grep -q "1000 answered" "$tmp/burst1000.txt"
grep -Eq "[1-9][0-9]* busy" "$tmp/burst1000.txt" || { echo "a queue of 32 should have refused some of 1 000"; exit 1; }
grep -q "requests: 1320 received" "$tmp/status.txt"
kill -TERM "$pid"; rc=0; wait "$pid" || rc=$?; pid=
[ $rc -eq 0 ] || { echo "afmd exited $rc on SIGTERM"; tail "$tmp/afmd.log"; exit 1; }
echo "afmd burst: ok"
