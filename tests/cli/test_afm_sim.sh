#!/usr/bin/env bash
# afm-sim: --help, bad usage, a bad model, and both simulations on one
# synthetic office with the default model: object search must see monitors
# from the eq. 6.4 viewpoints, and path planning must print every strategy
# with the shortest path as the length reference.
set -eu
root=$(cd "$(dirname "$0")/../.." && pwd)
bin=${AFM_BUILD:-build}/bin
model=$root/data/models/default.afm
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT

"$bin/afm-sim" --help | grep "usage: afm-sim nav|search" >/dev/null
set +e
"$bin/afm-sim" >/dev/null 2>&1; [ $? -eq 2 ] || { echo "no mode should exit 2"; exit 1; }
"$bin/afm-sim" fly >/dev/null 2>&1; [ $? -eq 2 ] || { echo "an unknown mode should exit 2"; exit 1; }
"$bin/afm-sim" --seeds 3:1 nav >/dev/null 2>&1; [ $? -eq 2 ] || { echo "bad --seeds should exit 2"; exit 1; }
for bad in "--reading diagonal" "--weight -1" "--sweep-w 1,,2" "--sweep-w x" "--sweep-tp -0.5" "--threshold -1" \
           "--poses skeletons,nms" "--poses" "--min-probability 1.5"; do
  # shellcheck disable=SC2086
  msg=$("$bin/afm-sim" $bad nav 2>&1); rc=$?
  [ $rc -eq 2 ] || { echo "'$bad' should exit 2, got $rc"; exit 1; }
  echo "$msg" | grep -q -- "${bad%% *}" || { echo "the error should name ${bad%% *}: $msg"; exit 1; }
done
"$bin/afm-sim" --help | grep -q -- "--reading R" || { echo "--help should describe --reading"; exit 1; }
echo "afm-model 1" > "$tmp/bad.afm"
msg=$("$bin/afm-sim" -m "$tmp/bad.afm" search 2>&1); rc=$?
set -e
[ $rc -eq 1 ] || { echo "a bad model should exit 1, got $rc"; exit 1; }
echo "$msg" | grep -q "bad.afm" || { echo "the error should name the model: $msg"; exit 1; }

"$bin/afm-sim" -m "$model" --seeds 2:3 --poses skeletons search > "$tmp/search"
cat "$tmp/search"
seen=$(sed -n 's/^monitors seen  *\([0-9]*\)  *[0-9]*$/\1/p' "$tmp/search")
[ "${seen:-0}" -ge 1 ] || { echo "eq. 6.4 views should see a monitor in office 2, got '${seen:-}'"; exit 1; }

# Every pose source, each beside its even coverage: three column pairs, the
# same monitors in each, and the positives outnumbering the skeletons.
"$bin/afm-sim" -m "$model" --seeds 2:3 search > "$tmp/search3"
cat "$tmp/search3"
grep -q "^poses eq. 6.4 sums over  *skeletons  *positives  *likelihood" "$tmp/search3" \
  || { echo "the table should name the three pose sources"; exit 1; }
grep -Eq "^monitors in the offices( +4){6}$" "$tmp/search3" || { echo "office 2 has 4 monitors in every column"; exit 1; }
read -r nsk npos nlik < <(sed -n 's/^poses in the offices  *\([0-9]*\)  *\([0-9]*\)  *\([0-9]*\)$/\1 \2 \3/p' "$tmp/search3")
[ "${npos:-0}" -gt "${nsk:-0}" ] && [ "${nlik:-0}" -gt "${nsk:-0}" ] \
  || { echo "positives ($npos) and likelihood cells ($nlik) should outnumber the skeletons ($nsk)"; exit 1; }
grep -q "^8 work places .*, 4 of them facing a monitor" "$tmp/search3" || { echo "the work places line is missing"; exit 1; }

"$bin/afm-sim" -m "$model" --seeds 2:3 --tasks 4 --people chairs nav > "$tmp/nav"
cat "$tmp/nav"
for s in "shortest path (w = 0)" "GPMD, affordance cost" "GPMD, eq. 7.1 spread over 1.2 m" "GPMD, proxemic cost" \
         "Alg. 3, cost round the robot" "Alg. 3 on eq. 7.1 spread"; do
  grep -q "^$s" "$tmp/nav" || { echo "missing the row '$s'"; exit 1; }
done
grep -q "^shortest path (w = 0)  *1.000 " "$tmp/nav" || { echo "the shortest path's ratio should be 1"; exit 1; }
grep -q "means over 4 tasks" "$tmp/nav"

# Both readings, the sweep and the picture: every row of the sweep, the
# shortest path as its reference, and a PNG.
"$bin/afm-sim" -m "$model" --seeds 2:3 --tasks 3 --people chairs --reading cell --weight 0.1 --sweep \
  --sweep-w 0.1,1 --sweep-tp 0,0.25 --picture "$tmp/nav.png" nav > "$tmp/sweep"
cat "$tmp/sweep"
grep -q "GPMD and Alg. 3: cell reading, w = 0.1" "$tmp/sweep" || { echo "the header should name the reading"; exit 1; }
for cost in "eq. 7.1" "eq. 7.1 spread" proxemic oracle; do
  for r in line cell; do
    for w in 0.1 1; do
      grep -q "^GPMD $cost, $r, w = $w " "$tmp/sweep" || { echo "missing the sweep row GPMD $cost, $r, w = $w"; exit 1; }
    done
  done
done
for cost in "eq. 7.1" "eq. 7.1 spread" proxemic; do
  for tp in 0 0.25; do
    grep -q "^Alg. 3 $cost, T_p = $tp " "$tmp/sweep" || { echo "missing the sweep row Alg. 3 $cost, T_p = $tp"; exit 1; }
  done
done
[ "$(grep -c '^shortest path (w = 0)  *1.000 ' "$tmp/sweep")" -eq 2 ] || { echo "both tables start with the shortest path"; exit 1; }
head -c 8 "$tmp/nav.png" | od -An -c | grep -q "P   N   G" || { echo "--picture should write a PNG"; exit 1; }
