#!/usr/bin/env bash
# make soak: afmd for SOAK_MINUTES (default 30) under load, over udpm://
# inside a private network namespace (tests/cli/netns.sh). The committed
# office log is replayed in a loop at 10x (lcm-logplayer) while
# `afmctl load` sends 20 requests a second (plans, object searches, human
# detections). After SOAK_WARMUP seconds (default 60) afmd's resident set
# is taken as the start; at the end, again. Passes when afmd never died,
# no reply was lost and the resident set grew by at most 5 %. Prints the
# figures daemon/README.md quotes.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
BUILD=${BUILD:-build}
bin=$root/$BUILD/bin
case $BUILD in /*) bin=$BUILD/bin ;; esac
minutes=${SOAK_MINUTES:-30}
warmup=${SOAK_WARMUP:-60}
rate=${SOAK_RATE:-20}
log=$root/data/logs/office-3.lcmlog
command -v lcm-logplayer >/dev/null || { echo "soak: lcm-logplayer not installed (liblcm-bin)" >&2; exit 1; }
if [ "${AFM_NETNS:-}" != 1 ]; then
  exec "$root/tests/cli/netns.sh" bash "$0" "$@"
fi

tmp=$(mktemp -d)
pid= player=
cleanup() {
  [ -n "$player" ] && kill "$player" 2>/dev/null
  [ -n "$pid" ] && kill -9 "$pid" 2>/dev/null
  rm -rf "$tmp"
}
trap cleanup EXIT
url='udpm://239.255.76.67:7667?ttl=0'
ctl() { "$bin/afmctl" --url "$url" "$@"; }
rss_kb() { awk '/^VmRSS:/ {print $2}' "/proc/$pid/status"; }
stops=$("$bin/afmctl" synth-log --kind office --seed 3 --size 4.5 --stops 5 --out "$tmp/same.lcmlog" | sed -n 's/^camera stops: //p')
start=$(echo "$stops" | awk '{print $1}'); goal=$(echo "$stops" | awk '{print $NF}')

"$bin/afmd" --model "$root/data/models/default.afm" --lcm-url "$url" --state-dir "$tmp/state" --publish-period 1 \
  --robot-radius 0.1 > "$tmp/afmd.log" 2>&1 &
pid=$!
ctl status -t 10 > /dev/null
# A map first (the log once; wait for an empty scan queue), then the loop,
# which keeps that queue full.
lcm-logplayer --lcm-url="$url" --speed=10 "$log" > /dev/null 2>&1
ctl wait --scans 5 -t 600 -q
( while :; do lcm-logplayer --lcm-url="$url" --speed=10 "$log" > /dev/null 2>&1 || exit; done ) &
player=$!
total=$((minutes * 60))
[ "$total" -gt "$warmup" ] || { echo "soak: SOAK_MINUTES must exceed the warm-up (${warmup} s)" >&2; exit 2; }
echo "soak: afmd pid $pid, $minutes min at $rate requests/s, log replayed at 10x; warming up ${warmup} s"
ctl load --seconds "$warmup" --rate "$rate" --start "$start" --goal "$goal" -t 30 > "$tmp/warmup.txt" || true
rss0=$(rss_kb)
echo "soak: resident set after warm-up $((rss0 / 1024)) MB"
rc=0
ctl load --seconds $((total - warmup)) --rate "$rate" --start "$start" --goal "$goal" -t 30 | tee "$tmp/load.txt" || rc=$?
if ! kill -0 "$pid" 2>/dev/null; then
  tail -n 30 "$tmp/afmd.log"; echo "soak: FAILED: afmd died"; exit 1
fi
rss1=$(rss_kb)
ctl status | tee "$tmp/status.txt"
growth=$(awk -v a="$rss0" -v b="$rss1" 'BEGIN { printf "%.1f", 100 * (b - a) / a }')
echo "soak: resident set $((rss0 / 1024)) MB after warm-up, $((rss1 / 1024)) MB at the end: ${growth} % growth"
kill "$player" 2>/dev/null || true; player=
kill -TERM "$pid"; src=0; wait "$pid" || src=$?; pid=
[ "$src" -eq 0 ] || { tail -n 20 "$tmp/afmd.log"; echo "soak: FAILED: afmd exited $src on SIGTERM"; exit 1; }
[ "$rc" -eq 0 ] || { echo "soak: FAILED: replies were lost"; exit 1; }
awk -v g="$growth" 'BEGIN { exit !(g <= 5) }' || { echo "soak: FAILED: the resident set grew more than 5 %"; exit 1; }
echo "soak: passed"
