#!/usr/bin/env bash
# afmd's grids for ROS 2 (daemon/dds.h, daemon/ros2/README.md), between two
# processes: afm-dds-writer publishes known grids with DdsPublisher and stays
# in the domain; afm-dds-reader, started only after that, subscribes as a
# ROS 2 node would (nav_msgs::msg::dds_::OccupancyGrid_, RELIABLE,
# TRANSIENT_LOCAL, KEEP_LAST(1), XCDR1 only) and must still get the last
# grid of each topic, with the bytes in ROS 2's layout and the cells,
# stamp, frame, resolution and origin converted as dds.h says. Then the
# real afmd --dds, replaying the committed office log, must publish its
# sitting-working grid to a reader.
#
# DDS stays off the host's network: inside tests/cli/netns.sh (a private
# namespace with only lo) when namespaces are permitted, else on lo with
# multicast off and unicast discovery (CYCLONEDDS_URI below) in a domain
# picked from the PID. Skips (77) when DDS cannot start here.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
build=${AFM_BUILD:-build}
reader=$build/tests/afm-dds-reader
writer=$build/tests/afm-dds-writer
for b in "$reader" "$writer"; do
  [ -x "$b" ] || { echo "$b not built"; exit 1; }
done
"$reader" --help | grep "usage: afm-dds-reader" >/dev/null
"$writer" --help | grep "usage: afm-dds-writer" >/dev/null
if "$reader" --domain 233 >/dev/null 2>&1; then echo "reader accepted domain 233"; exit 1; fi

if [ "${AFM_NETNS:-}" != 1 ]; then
  if "$here/netns.sh" true >/dev/null 2>&1; then
    exec "$here/netns.sh" bash "$0" "$@"
  fi
  echo "no private network namespace here; DDS on lo only"
  domain=$((100 + $$ % 100))
else
  domain=7
fi

export CYCLONEDDS_URI='<CycloneDDS><Domain id="any"><General><Interfaces><NetworkInterface name="lo"/></Interfaces><AllowMulticast>false</AllowMulticast></General><Discovery><ParticipantIndex>auto</ParticipantIndex><Peers><Peer address="127.0.0.1"/></Peers></Discovery></Domain></CycloneDDS>'

tmp=$(mktemp -d)
writer_pid= reader_pid=
cleanup() {
  if [ -n "$writer_pid" ]; then kill "$writer_pid" 2>/dev/null || true; fi
  if [ -n "$reader_pid" ]; then kill "$reader_pid" 2>/dev/null || true; fi
  rm -rf "$tmp"
}
trap cleanup EXIT

"$writer" --domain "$domain" --hold-ms 60000 >"$tmp/writer.log" 2>&1 &
writer_pid=$!
for _ in $(seq 200); do
  grep -q '^published$' "$tmp/writer.log" && break
  if ! kill -0 "$writer_pid" 2>/dev/null; then
    rc=0; wait "$writer_pid" || rc=$?
    writer_pid=
    cat "$tmp/writer.log"
    if [ "$rc" -eq 77 ]; then tail -n 1 "$tmp/writer.log"; exit 77; fi
    echo "afm-dds-writer failed (exit $rc)"; exit 1
  fi
  sleep 0.05
done
grep -q '^published$' "$tmp/writer.log" || { cat "$tmp/writer.log"; echo "afm-dds-writer did not publish"; exit 1; }
cat "$tmp/writer.log"
grep -q '^refused a malformed grid$' "$tmp/writer.log"
expect() { sed -n "s|^expect $1 fnv1a ||p" "$tmp/writer.log"; }

# Reads topic $1 into $tmp/$1.txt (slashes as '_'); the writer published
# before this reader existed.
read_topic() {
  local out=$tmp/${1//\//_}.txt rc=0
  "$reader" --domain "$domain" --topic "$1" --timeout-ms 10000 --linger-ms 500 >"$out" 2>&1 || rc=$?
  cat "$out"
  if [ "$rc" -eq 77 ]; then tail -n 1 "$out"; exit 77; fi
  [ "$rc" -eq 0 ] || { echo "afm-dds-reader on $1 failed (exit $rc)"; exit 1; }
}
# Checks that $tmp/<topic>.txt has exactly the line $2.
has() {
  local out=$tmp/${1//\//_}.txt
  grep -qxF -- "$2" "$out" || { echo "$1: expected the line '$2'"; exit 1; }
}

t=rt/afm/sitting_working
read_topic "$t"
has $t "type nav_msgs::msg::dds_::OccupancyGrid_"
grep -qxE 'encoding 0x000[01] XCDR1 (little|big)-endian' "$tmp/rt_afm_sitting_working.txt"
# KEEP_LAST(1): only the second sitting-working grid, not the 2 x 2 one.
has $t "samples 1"
has $t "stamp 1700000000.123456000"
has $t "map_load_time 1700000000.123456000"
has $t "frame_id map"
has $t "resolution 0.100000001"
has $t "width 5"
has $t "height 3"
has $t "origin 1.5 -2.25 0"
has $t "orientation 0 0 0 1"
has $t "cells 15"
# likelihood -1 0 49 50 149 / 150 5000 9949 9950 10000 / -1 12345 -7 1 51
has $t "row 0: -1 0 0 1 1"
has $t "row 1: 2 50 99 100 100"
has $t "row 2: -1 100 -1 0 1"
has $t "fnv1a $(expect $t)"

t=rt/afm/standing_working
read_topic "$t"
has $t "samples 1"
has $t "stamp -2.500000000"
has $t "frame_id odom"
has $t "resolution 0.0500000007"
has $t "width 1"
has $t "height 1"
has $t "origin -3 4 0"
has $t "row 0: 78"
has $t "fnv1a $(expect $t)"

# 200 000 cells: fragmented on the wire, reassembled intact.
t=rt/afm/sitting_relaxing
read_topic "$t"
has $t "samples 1"
has $t "width 500"
has $t "height 400"
has $t "cells 200000"
has $t "origin -25 -20 0"
has $t "fnv1a $(expect $t)"

# Nobody publishes here: the reader must say so and fail.
rc=0
"$reader" --domain "$domain" --topic rt/afm/nothing --timeout-ms 500 >"$tmp/nothing.txt" 2>&1 || rc=$?
[ "$rc" -eq 1 ] && grep -q "no sample on rt/afm/nothing" "$tmp/nothing.txt" \
  || { cat "$tmp/nothing.txt"; echo "reader on an empty topic: exit $rc"; exit 1; }

kill -TERM "$writer_pid"
rc=0; wait "$writer_pid" || rc=$?
writer_pid=
[ "$rc" -eq 0 ] || { cat "$tmp/writer.log"; echo "afm-dds-writer exited $rc after SIGTERM"; exit 1; }
grep -q '^left the domain$' "$tmp/writer.log"

# The real daemon: afmd --dds replaying the committed office log through
# LCM's file:// provider publishes its grids on DDS as it updates the map.
root=$(cd "$here/../.." && pwd)
afmd=$build/bin/afmd
[ -x "$afmd" ] || { echo "$afmd not built"; exit 1; }
"$reader" --domain "$domain" --topic rt/afm/sitting_working --timeout-ms 120000 >"$tmp/afmd_reader.txt" 2>&1 &
reader_pid=$!
"$afmd" --model "$root/data/models/default.afm" --lcm-url "file://$root/data/logs/office-3.lcmlog?speed=0" \
  --threads 1 --dds --dds-domain "$domain" 2>"$tmp/afmd.log" &
writer_pid=$!
# Until the reader has a grid, or afmd stops first (then it has failed:
# the log's first scan changes the map, and afmd publishes the grids then).
while kill -0 "$reader_pid" 2>/dev/null && kill -0 "$writer_pid" 2>/dev/null; do sleep 0.1; done
if ! kill -0 "$reader_pid" 2>/dev/null; then
  rc=0; wait "$reader_pid" || rc=$?
  reader_pid=
else
  arc=0; wait "$writer_pid" || arc=$?
  writer_pid=
  sleep 1
  kill "$reader_pid" 2>/dev/null || true
  wait "$reader_pid" 2>/dev/null || true
  reader_pid=
  tail -n 20 "$tmp/afmd.log"
  echo "afmd --dds stopped (exit $arc) before the reader had a grid"
  exit 1
fi
kill -TERM "$writer_pid" 2>/dev/null || true
arc=0; wait "$writer_pid" || arc=$?
writer_pid=
cat "$tmp/afmd_reader.txt"
[ "$rc" -eq 0 ] || { tail -n 20 "$tmp/afmd.log"; echo "no grid from afmd --dds (reader exit $rc)"; exit 1; }
[ "$arc" -eq 0 ] || { tail -n 20 "$tmp/afmd.log"; echo "afmd --dds exited $arc after SIGTERM"; exit 1; }
grep -q "DDS: publishing sitting-working grids on rt/afm/sitting_working" "$tmp/afmd.log" \
  || { cat "$tmp/afmd.log"; echo "afmd did not say where it publishes"; exit 1; }
t=afmd_reader
has $t "type nav_msgs::msg::dds_::OccupancyGrid_"
has $t "frame_id map"
has $t "orientation 0 0 0 1"
grep -qE '^stamp 17000000[0-9]{2}\.[0-9]{9}$' "$tmp/$t.txt" || { echo "afmd's stamp is not the log's"; exit 1; }
w=$(sed -n 's/^width //p' "$tmp/$t.txt"); h=$(sed -n 's/^height //p' "$tmp/$t.txt")
[ "${w:-0}" -gt 0 ] && [ "${h:-0}" -gt 0 ] || { echo "afmd published an empty grid"; exit 1; }

echo "ROS 2 OccupancyGrid over Cyclone DDS (late joiner; afmd --dds), domain $domain${AFM_NETNS:+ in a private network namespace}: ok"
