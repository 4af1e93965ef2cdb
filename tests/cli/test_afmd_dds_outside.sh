#!/usr/bin/env bash
# afmd's grids read by a DDS peer not built from afm's IDL: pip's
# cyclonedds (11.x, the Python a ROS 2 Jazzy or a scripting user has),
# with nav_msgs/msg/OccupancyGrid written as ROS 2's rosidl_generator_dds_idl
# writes it (tests/dds/ros2_grid_reader.py). Debian's Cyclone DDS 0.10 used
# to crash (SIGSEGV in its type lookup) after such a peer had been in the
# domain, and never matched it: afm's grids now carry no XTypes type
# information (idlc -t), as rmw_cyclonedds's do, and match by type name.
# Checked: afm-dds-writer's known grid arrives intact at the peer and the
# writer leaves the domain cleanly on SIGTERM; the real afmd --dds,
# replaying the committed office log, serves the peer and exits 0 on
# SIGTERM.
#
# The peer comes from PyPI into $BUILD/pyenv/dds (made once, outside the
# namespace); the test skips (77) when it cannot be installed or imported.
# DDS itself stays inside tests/cli/netns.sh (or on lo only, as
# test_afmd_dds.sh).
set -eu
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
build=${AFM_BUILD:-build}
case $build in /*) ;; *) build=$root/$build ;; esac
writer=$build/tests/afm-dds-writer
afmd=$build/bin/afmd
peer=$root/tests/dds/ros2_grid_reader.py
env=$build/pyenv/dds
py=$env/bin/python

if [ "${AFM_NETNS:-}" != 1 ] && [ "${AFM_DDS_LO:-}" != 1 ]; then
  if [ ! -x "$py" ] || ! "$py" -c 'import cyclonedds' 2>/dev/null; then
    rm -rf "$env"
    python3 -m venv "$env" >/dev/null 2>&1 && "$env/bin/pip" install -q 'cyclonedds>=0.10' >/dev/null 2>&1 ||
      { rm -rf "$env"; echo "cannot install pip's cyclonedds (no PyPI here?): skipped"; exit 77; }
  fi
  if "$here/netns.sh" true >/dev/null 2>&1; then
    exec "$here/netns.sh" bash "$0" "$@"
  fi
  echo "no private network namespace here; DDS on lo only"
  export AFM_DDS_LO=1
fi
"$py" -c 'import cyclonedds' 2>/dev/null || { echo "cyclonedds not importable from $py: skipped"; exit 77; }
domain=$((100 + $$ % 100))
[ "${AFM_NETNS:-}" = 1 ] && domain=9
export CYCLONEDDS_URI='<CycloneDDS><Domain id="any"><General><Interfaces><NetworkInterface name="lo"/></Interfaces><AllowMulticast>false</AllowMulticast></General><Discovery><ParticipantIndex>auto</ParticipantIndex><Peers><Peer address="127.0.0.1"/></Peers></Discovery></Domain></CycloneDDS>'

tmp=$(mktemp -d)
pid=
cleanup() { [ -n "$pid" ] && kill -9 "$pid" 2>/dev/null; rm -rf "$tmp"; }
trap cleanup EXIT

# Stops $pid with SIGTERM; fails unless it exits 0.
stop() { # what log
  kill -TERM "$pid" 2>/dev/null || true
  local rc=0; wait "$pid" || rc=$?
  pid=
  [ "$rc" -eq 0 ] || { tail -n 20 "$2"; echo "$1 exited $rc on SIGTERM after the outside peer"; exit 1; }
}

"$writer" --domain "$domain" --hold-ms 60000 > "$tmp/writer.log" 2>&1 &
pid=$!
for _ in $(seq 200); do grep -q '^published$' "$tmp/writer.log" && break; sleep 0.05; done
grep -q '^published$' "$tmp/writer.log" || { cat "$tmp/writer.log"; echo "afm-dds-writer did not publish"; exit 1; }
"$py" "$peer" --domain "$domain" --topic rt/afm/sitting_working --timeout 20 | tee "$tmp/peer.txt"
grep -qx "grid 5x3 res 0.100 frame map cells 15" "$tmp/peer.txt"
"$py" "$peer" --domain "$domain" --topic rt/afm/sitting_relaxing --timeout 20 | tee "$tmp/peer2.txt"
grep -q "^grid 500x400 .* cells 200000$" "$tmp/peer2.txt" # fragmented on the wire
sleep 1 # the peer's participant has left; the writer must survive that too
kill -0 "$pid" || { cat "$tmp/writer.log"; echo "afm-dds-writer died after the outside peer left"; exit 1; }
stop afm-dds-writer "$tmp/writer.log"
grep -q '^left the domain$' "$tmp/writer.log"
! grep -q "invalid type object" "$tmp/writer.log" || { echo "type objects exchanged after all"; exit 1; }

"$afmd" --model "$root/data/models/default.afm" --lcm-url "file://$root/data/logs/office-3.lcmlog?speed=0" \
  --threads 1 --dds --dds-domain "$domain" 2> "$tmp/afmd.log" &
pid=$!
"$py" "$peer" --domain "$domain" --topic rt/afm/sitting_working --timeout 120 | tee "$tmp/afmd_peer.txt"
grep -Eq "^grid [0-9]+x[0-9]+ res 0\.[0-9]+ frame map cells [1-9][0-9]*$" "$tmp/afmd_peer.txt"
sleep 1
kill -0 "$pid" 2>/dev/null || { tail -n 20 "$tmp/afmd.log"; echo "afmd died after the outside peer"; exit 1; }
stop "afmd --dds" "$tmp/afmd.log"
echo "afmd grids read by pip's cyclonedds ($("$py" -c 'import importlib.metadata as m; print(m.version("cyclonedds"))')), domain $domain: ok"
