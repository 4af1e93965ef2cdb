#!/usr/bin/env bash
# make demo: afm's main job, on data it makes itself.
#
#  1. Offline: a furnished synthetic office as an RGB-D camera would have
#     scanned it, the voxel scene afm sees in it, its marked seats and desks
#     expanded into ground-truth poses, and the affordance map the default
#     model (data/models/default.afm) infers — where people would sit and
#     relax, sit and work, or stand and work.
#  2. The daemon: afmd starts with the default model, the bundled log of a
#     robot's scans (data/logs/office-3.lcmlog) is played to it over LCM,
#     then a path and an object search are asked with afmctl, their pictures
#     drawn, and afmd stopped cleanly (it snapshots its map).
#
# Everything lands in build/demo/. LCM runs inside a private network
# namespace when the system allows one (tests/cli/netns.sh), else on this
# host only (udpm with ttl=0).
set -euo pipefail
BUILD=${BUILD:-build}
bin=$BUILD/bin
out=$BUILD/demo
mkdir -p "$out"

if [ "${AFM_DEMO_STAGE:-}" != daemon ]; then
  echo "== afm-synth: a synthetic office (seed 7)"
  "$bin/afm-synth" --kind office --seed 7 --out "$out/office"

  echo
  echo "== afm-scene: what afm sees in it"
  "$bin/afm-scene" -o "$out/office/views" "$out/office/room.ply"

  echo
  echo "== afm-label: marked regions expanded into ground-truth poses"
  "$bin/afm-label" --labels "$out/office/labels.json" --out "$out/office/labels-expanded.json" \
    --plan "$out/office/labels.png" "$out/office/room.ply"

  echo
  echo "== afm-map: the affordance map with the default model"
  "$bin/afm-map" --model data/models/default.afm --out "$out/office/map" --check-collisions "$out/office/room.ply"

  echo
  echo "== afmd: the daemon, fed a robot's scans over LCM"
  if [ "$(id -u)" -eq 0 ] || unshare -rn true 2>/dev/null; then
    AFM_DEMO_STAGE=daemon BUILD=$BUILD tests/cli/netns.sh bash "$0" && rc=0 || rc=$?
    [ $rc -eq 77 ] && AFM_DEMO_STAGE=daemon BUILD=$BUILD bash "$0" || [ $rc -eq 0 ]
  else
    AFM_DEMO_STAGE=daemon BUILD=$BUILD bash "$0"
  fi

  echo
  echo "Pictures:"
  ls -1 "$out"/office/*.png "$out"/office/views/*.png "$out"/office/map/*.png "$out"/afmd/*.png | sed 's/^/  /'
  echo "3D skeleton map (MeshLab, CloudCompare): $out/office/map/skeletons.ply"
  exit 0
fi

# --- the daemon stage ---
url='udpm://239.255.76.67:7667?ttl=0'
d=$out/afmd
rm -rf "$d" && mkdir -p "$d"
ctl() { "$bin/afmctl" --url "$url" "$@"; }
# Where the robot stood in the logged room: free floor to plan between.
stops=$("$bin/afmctl" synth-log --kind office --seed 3 --size 4.5 --stops 5 --out "$d/regenerated.lcmlog" |
  sed -n 's/^camera stops: //p')
start=$(echo "$stops" | awk '{print $1}'); goal=$(echo "$stops" | awk '{print $NF}')

"$bin/afmd" --model data/models/default.afm --lcm-url "$url" --state-dir "$d/state" --write-map "$d/map" \
  --publish-period 1 --robot-radius 0.1 2> "$d/afmd.log" &
pid=$!
trap 'kill -9 $pid 2>/dev/null || true' EXIT
ctl status -t 10 > /dev/null
echo "afmd is up (pid $pid, log $d/afmd.log); playing data/logs/office-3.lcmlog"
lcm-logplayer --lcm-url="$url" data/logs/office-3.lcmlog > /dev/null
ctl wait --scans 5 -t 300 -q
ctl plan --start "$start" --goal "$goal" --png "$d/plan.png"
ctl search --start "$start" --png "$d/search.png" || true # a room may hold no likely monitor
ctl status
kill -TERM "$pid"
wait "$pid"
trap - EXIT
echo "afmd stopped cleanly; its map: $d/map/, its snapshot: $d/state/map.ot"
