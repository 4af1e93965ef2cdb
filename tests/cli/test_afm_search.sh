#!/usr/bin/env bash
# afm-search: --help, bad usage, a search for monitors in a synthetic office
# with the default model (viewpoints printed in tour order, search.png,
# viewpoints.json), the same from afm-map's directory, and the errors a user
# meets: a start in an obstacle, an unknown object or affordance, an
# unreadable map directory.
set -eu
root=$(cd "$(dirname "$0")/../.." && pwd)
bin=${AFM_BUILD:-build}/bin
model=$root/data/models/default.afm
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT

fails() { # fails STATUS PATTERN CMD...: CMD exits STATUS and says PATTERN on stderr
  local want=$1 pat=$2 rc; shift 2
  set +e; "$@" >"$tmp/out" 2>"$tmp/err"; rc=$?; set -e
  [ "$rc" -eq "$want" ] || { echo "expected exit $want, got $rc: $*"; cat "$tmp/err"; exit 1; }
  grep -q -- "$pat" "$tmp/err" || { echo "expected '$pat' in the error of: $*"; cat "$tmp/err"; exit 1; }
}
json_ok() { if command -v python3 >/dev/null; then python3 -c 'import json,sys; json.load(open(sys.argv[1]))' "$1"; fi; }

"$bin/afm-search" --help | grep "usage: afm-search --model MODEL --start X,Y" >/dev/null
"$bin/afm-search" --help | grep "^exit status:" >/dev/null
fails 2 "give the scan" "$bin/afm-search"
fails 2 "start is required" "$bin/afm-search" -m "$model" scan.ply
fails 2 "give --model" "$bin/afm-search" --start 1,1 scan.ply
fails 2 "no view model for the object 'cup'" "$bin/afm-search" -m "$model" --object cup --start 1,1 scan.ply
fails 2 "max-viewpoints must be" "$bin/afm-search" -m "$model" -n 0 --start 1,1 scan.ply
fails 2 "poses is 'skeletons', 'positives' or 'likelihood'" "$bin/afm-search" -m "$model" --poses all --start 1,1 scan.ply
fails 2 "need --model" "$bin/afm-search" --map "$tmp" --poses positives --start 1,1 scan.ply
fails 2 "min-probability must be in" "$bin/afm-search" -m "$model" --min-probability 2 --start 1,1 scan.ply

"$bin/afm-synth" -q --kind office --seed 3 --no-ply --out "$tmp/room"
room=$tmp/room/room.pcd
start=$("$bin/afm-plan" --free-points=1 "$room")

"$bin/afm-search" -m "$model" -j 1 --start "$start" -o "$tmp/search" "$room" > "$tmp/log"
cat "$tmp/log"
grep -q "viewpoints for a monitor, in tour order from" "$tmp/log"
grep -q "^tour length [0-9.]* m$" "$tmp/log"
n=$(grep -cE '^ +[0-9]+ +-?[0-9.]+ +-?[0-9.]+ +[0-9.]+ deg ' "$tmp/log" || true)
# The office has desks with chairs: the skeleton map gives several viewpoints.
[ "$n" -ge 3 ] || { echo "expected at least 3 viewpoints, got $n"; exit 1; }
p=$tmp/search/search.png
[ -s "$p" ] && [ "$(head -c 8 "$p" | od -An -tx1 | tr -d ' \n')" = 89504e470d0a1a0a ] || { echo "no search.png"; exit 1; }
j=$tmp/search/viewpoints.json
json_ok "$j"
for k in '"format": "afm-viewpoints 1"' '"frame": "map"' '"object": "monitor"' '"affordance": "sitting-working"' \
         '"skeletons": ' '"tour_length": ' '"viewpoints": \[' '{"order": 1, "x": ' '"theta": ' '"likelihood": ' \
         '"leg": ' '"path": \[\['; do
  grep -q "$k" "$j" || { echo "viewpoints.json lacks $k"; exit 1; }
done
[ "$(grep -c '"order": ' "$j")" -eq "$n" ] || { echo "viewpoints.json should hold the $n viewpoints"; exit 1; }

grep -q '"poses": {"source": "skeletons", "n": ' "$j" || { echo "viewpoints.json should name the pose source"; exit 1; }

# Eq. 6.4 over every positive pose: more poses than skeletons, still viewpoints.
"$bin/afm-search" -q -m "$model" -j 1 --poses positives --start "$start" -o "$tmp/pos" "$room" > "$tmp/log4"
npos=$(sed -n 's/.*"poses": {"source": "positives", "n": \([0-9]*\)}.*/\1/p' "$tmp/pos/viewpoints.json")
nsk=$(sed -n 's/.*"skeletons": \([0-9]*\),.*/\1/p' "$tmp/pos/viewpoints.json")
[ "${npos:-0}" -gt "${nsk:-0}" ] || { echo "the positives ($npos) should outnumber the skeletons ($nsk)"; exit 1; }
[ "$(grep -c '"order": ' "$tmp/pos/viewpoints.json")" -ge 3 ] || { echo "the positives should give viewpoints"; exit 1; }

# From afm-map's directory: the same viewpoints and tour.
"$bin/afm-map" -q -j 1 -m "$model" -o "$tmp/map" --no-pictures "$room"
"$bin/afm-search" -q --map "$tmp/map" --start "$start" -o "$tmp/search2" "$room" > /dev/null
cmp <(grep -v '"scan"\|"map"' "$j") <(grep -v '"scan"\|"map"' "$tmp/search2/viewpoints.json") ||
  { echo "the map from afm-map should give the inferred map's viewpoints"; exit 1; }

# Errors.
fails 1 "is outside the map" "$bin/afm-search" --map "$tmp/map" --start -500,0 "$room"
origin=$(sed -n 's/.*"origin": \[\([-0-9.e]*\), \([-0-9.e]*\)\].*/\1 \2/p' "$j")
corner=$(echo "$origin" | awk '{printf "%.2f,%.2f", $1 + 0.05, $2 + 0.05}')
fails 1 "start .* is in an obstacle.*nearest free point is" "$bin/afm-search" --map "$tmp/map" --start "$corner" "$room"
fails 1 "no affordance 'cooking'" "$bin/afm-search" --map "$tmp/map" -a cooking --start "$start" "$room"
fails 1 "cannot read the map" "$bin/afm-search" --map "$tmp/nomap" --start "$start" "$room"
echo "all afm-search checks passed"
