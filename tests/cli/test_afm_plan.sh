#!/usr/bin/env bash
# afm-plan: --help, bad usage, --free-points, a plan across a synthetic
# office with the default model (printed results, plan.png, social-cost.png,
# paths.json), the same from afm-map's directory with the proxemic cost, and
# the errors a user meets: a start outside the map, a goal in an obstacle, an
# unknown affordance, an unreadable map directory or scan.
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
png() { [ -s "$1" ] && [ "$(head -c 8 "$1" | od -An -tx1 | tr -d ' \n')" = 89504e470d0a1a0a ] ||
  { echo "$1 is not a PNG"; exit 1; }; }
json_ok() { if command -v python3 >/dev/null; then python3 -c 'import json,sys; json.load(open(sys.argv[1]))' "$1"; fi; }

"$bin/afm-plan" --help | grep "usage: afm-plan --model MODEL --start X,Y --goal X,Y" >/dev/null
"$bin/afm-plan" --help | grep "^exit status:" >/dev/null
fails 2 "give the scan" "$bin/afm-plan"
fails 2 "start and --goal are required" "$bin/afm-plan" -m "$model" scan.ply
fails 2 "needs X,Y" "$bin/afm-plan" -m "$model" --start 1 --goal 2,3 scan.ply
fails 2 "not both" "$bin/afm-plan" -m "$model" --map "$tmp" --start 1,1 --goal 2,3 scan.ply
fails 2 "give --model" "$bin/afm-plan" --start 1,1 --goal 2,3 scan.ply
fails 2 "affordance' or 'proxemic" "$bin/afm-plan" -m "$model" --cost fancy --start 1,1 --goal 2,3 scan.ply
fails 2 "unknown option" "$bin/afm-plan" --bogus scan.ply
fails 2 "spread must be in" "$bin/afm-plan" -m "$model" --spread -1 --start 1,1 --goal 2,3 scan.ply
fails 2 "reading is 'line' or 'cell'" "$bin/afm-plan" -m "$model" --reading diagonal --start 1,1 --goal 2,3 scan.ply
fails 1 "nothing.pcd" "$bin/afm-plan" -m "$model" --start 1,1 --goal 2,3 "$tmp/nothing.pcd"

"$bin/afm-synth" -q --kind office --seed 3 --no-ply --out "$tmp/room"
room=$tmp/room/room.pcd

# Free points: X,Y lines, far apart, on one free area.
"$bin/afm-plan" --free-points "$room" > "$tmp/free"
cat "$tmp/free"
[ "$(wc -l < "$tmp/free")" -eq 6 ] || { echo "--free-points should print 6 points"; exit 1; }
grep -qvE '^-?[0-9]+\.[0-9]+,-?[0-9]+\.[0-9]+$' "$tmp/free" && { echo "--free-points: not X,Y lines"; exit 1; }
[ "$("$bin/afm-plan" --free-points=2 "$room" | wc -l)" -eq 2 ]
start=$(sed -n 1p "$tmp/free") goal=$(sed -n 2p "$tmp/free")

# A plan with the affordance cost of eq. 7.1, the map inferred.
"$bin/afm-plan" -m "$model" -j 1 --start "$start" --goal "$goal" -o "$tmp/plan" "$room" > "$tmp/log"
cat "$tmp/log"
grep -q "^P_S shortest path: *[0-9.]* m" "$tmp/log"
grep -q "^P_A GPMD (w = 1): *[0-9.]* m" "$tmp/log"
grep -q "^Alg. 3 follows P_[AS] .*T_p = 25 %" "$tmp/log"
png "$tmp/plan/plan.png"; png "$tmp/plan/social-cost.png"
j=$tmp/plan/paths.json
json_ok "$j"
for k in '"format": "afm-paths 1"' '"frame": "map"' '"grid": {"nx": ' '"robot_radius": 0.3' \
         '"social_cost": {"kind": "affordance", "affordances": \["sitting-working"\]' '"w": 1' \
         '"path_threshold": 0.25' '"chosen": "' '"excess": ' '"reason": "' \
         '"shortest": {"length": ' '"gpmd": {"length": ' '"points": \[\['; do
  grep -q "$k" "$j" || { echo "paths.json lacks $k"; exit 1; }
done
grep -q "\"start\": \[${start/,/, }\]" "$j" || { echo "paths.json: start should be [$start]"; exit 1; }

# Eq. 7.1's cost spread over a person's personal space, in the cell reading.
"$bin/afm-plan" -q -m "$model" -j 1 --spread 1.2 --reading cell -w 0.05 --start "$start" --goal "$goal" \
  -o "$tmp/spread" "$room" > "$tmp/log3"
cat "$tmp/log3"
grep -q '"spread": 1.2}' "$tmp/spread/paths.json" || { echo "paths.json should record the spread"; exit 1; }
grep -q '"reading": "cell"' "$tmp/spread/paths.json" || { echo "paths.json should record the reading"; exit 1; }
grep -q '"reading": "line"' "$j" || { echo "the default reading is line"; exit 1; }

# From afm-map's directory, with the proxemic cost and a strict T_p.
"$bin/afm-map" -q -j 1 -m "$model" -o "$tmp/map" --no-pictures "$room"
"$bin/afm-plan" -q --map "$tmp/map" --scan "$room" --cost proxemic --path-threshold 0 \
  --start "$start" --goal "$goal" -o "$tmp/prox" > "$tmp/log2"
cat "$tmp/log2"
grep -q '"kind": "proxemic"' "$tmp/prox/paths.json"
grep -q '"map": {"dir": ' "$tmp/prox/paths.json"
png "$tmp/prox/plan.png"
# The same map read back gives the same paths as the inferred one.
"$bin/afm-plan" -q --map "$tmp/map" --start "$start" --goal "$goal" -o "$tmp/plan2" "$room" >/dev/null
cmp <(grep -v '"scan"\|"map"' "$tmp/plan/paths.json") <(grep -v '"scan"\|"map"' "$tmp/plan2/paths.json") ||
  { echo "the map from afm-map should plan as the inferred one"; exit 1; }

# Errors.
fails 1 "is outside the map: x in" "$bin/afm-plan" --map "$tmp/map" --start 500,0 --goal "$goal" "$room"
origin=$(sed -n 's/.*"origin": \[\([-0-9.e]*\), \([-0-9.e]*\)\].*/\1 \2/p' "$j")
corner=$(echo "$origin" | awk '{printf "%.2f,%.2f", $1 + 0.05, $2 + 0.05}')
fails 1 "goal .* is in an obstacle.*nearest free point is" "$bin/afm-plan" --map "$tmp/map" --start "$start" \
  --goal "$corner" "$room"
fails 1 "no affordance 'cooking' (it has: sitting-relaxing, sitting-working, standing-working)" \
  "$bin/afm-plan" --map "$tmp/map" -a cooking --start "$start" --goal "$goal" "$room"
fails 1 "default.afm: no affordance 'cooking'" "$bin/afm-plan" -m "$model" -a cooking --start "$start" --goal "$goal" "$room"
fails 1 "cannot read the map: no such directory" "$bin/afm-plan" --map "$tmp/nomap" --start "$start" --goal "$goal" "$room"
mkdir "$tmp/emptymap"
fails 1 "cannot read the map: .*skeletons.json" "$bin/afm-plan" --map "$tmp/emptymap" --start "$start" \
  --goal "$goal" "$room"
echo "afm-model 1" > "$tmp/bad.afm"
fails 1 "bad.afm" "$bin/afm-plan" -m "$tmp/bad.afm" --start "$start" --goal "$goal" "$room"
echo "all afm-plan checks passed"
