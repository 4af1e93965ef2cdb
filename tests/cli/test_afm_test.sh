#!/usr/bin/env bash
# afm-test: --help, bad usage and bad files exit as documented; the default
# model on a synthetic office it never trained on (seed 11; the benchmark
# set is seeds 0-5) finds its sitting-working poses; and, when the shared
# ScanNet scan is present, the committed ScanNet labels are tested.
set -eu
cd "$(dirname "$0")/../.."
build=${AFM_BUILD:-build}
data=${AFM_SHARED_DATA:-../shared/data}
bin=$build/bin/afm-test
model=data/models/default.afm
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT

"$bin" --help | grep "usage: afm-test" >/dev/null
set +e
"$bin" "$tmp" >/dev/null 2>&1; [ $? -eq 2 ] || { echo "no model should exit 2"; exit 1; }
"$bin" -m "$model" >/dev/null 2>&1; [ $? -eq 2 ] || { echo "no room should exit 2"; exit 1; }
"$bin" -m "$model" --threads x "$tmp" >/dev/null 2>&1; [ $? -eq 2 ] || { echo "a bad --threads should exit 2"; exit 1; }
msg=$("$bin" -m "$model" -a flying "$tmp" 2>&1); rc=$?
[ $rc -eq 2 ] && echo "$msg" | grep -q "no affordance 'flying'" || { echo "unknown affordance: $rc $msg"; exit 1; }
msg=$("$bin" -q -m "$model" "$tmp/none" 2>&1); rc=$?
[ $rc -eq 1 ] && echo "$msg" | grep -q "none" || { echo "a missing room should exit 1 naming it: $rc $msg"; exit 1; }
printf 'not a model' > "$tmp/bad.afm"
msg=$("$bin" -q -m "$tmp/bad.afm" "$tmp" 2>&1); rc=$?
[ $rc -eq 1 ] && echo "$msg" | grep -q "bad.afm" || { echo "a corrupt model should exit 1 naming it: $rc $msg"; exit 1; }
set -e

"$build/bin/afm-synth" -q --kind office --seed 11 --no-pcd --out "$tmp/office-11"
"$bin" -q -m "$model" --csv "$tmp/t.csv" "$tmp/office-11" > "$tmp/out.txt"
grep -q "^room .*affordance .*F1" "$tmp/out.txt"
head -1 "$tmp/t.csv" | grep -q "^room,affordance,predicted,tp,truth,found,precision,recall,f1,best_truth,above$"
# sitting-working: every ground-truth cell found, F1 well above chance.
awk -F, '$2 == "sitting-working" { if ($5 > 0 && $6 == $5 && $9 > 0.5) ok = 1 } END { exit !ok }' "$tmp/t.csv" ||
  { echo "the default model should find office-11's sitting-working poses:"; cat "$tmp/out.txt"; exit 1; }
[ "$(wc -l < "$tmp/t.csv")" -eq 4 ] || { echo "one CSV row per affordance expected"; cat "$tmp/t.csv"; exit 1; }

# --pictures: one PNG per room and affordance, made if missing; a directory
# that cannot be made is an error naming it.
"$bin" -q -m "$model" -a sitting-working --pictures "$tmp/pics" "$tmp/office-11" > /dev/null
png=$tmp/pics/office-11-sitting-working.png
[ "$(head -c 8 "$png" | od -An -tx1 | tr -d ' \n')" = 89504e470d0a1a0a ] || { echo "$png is not a PNG"; exit 1; }
[ "$(ls "$tmp/pics" | wc -l)" -eq 1 ] || { echo "--pictures -a sitting-working should draw one picture"; ls "$tmp/pics"; exit 1; }
set +e
msg=$("$bin" -q -m "$model" --pictures "$tmp/bad.afm/pics" "$tmp/office-11" 2>&1); rc=$?
set -e
[ $rc -eq 1 ] && echo "$msg" | grep -q "bad.afm/pics" || { echo "an impossible --pictures dir: $rc $msg"; exit 1; }

# --loo-threshold: office-11 gets the threshold best on office-12 and the
# other way round; the model's own threshold is a candidate, so the F1
# reported on the other room is at least that room's F1 at it.
"$build/bin/afm-synth" -q --kind office --seed 12 --no-pcd --out "$tmp/g2/office-12"
mkdir -p "$tmp/g1" && ln -s "$tmp/office-11" "$tmp/g1/office-11"
"$bin" -m "$model" -a sitting-working --csv "$tmp/own.csv" "$tmp/g1/office-11" "$tmp/g2/office-12" > /dev/null 2>&1
"$bin" -m "$model" -a sitting-working --loo-threshold "$tmp/g1/office-11" "$tmp/g2/office-12" > "$tmp/loo.txt" 2> "$tmp/loo.err"
for pair in "office-11 office-12" "office-12 office-11"; do
  set -- $pair
  tuned=$(sed -n "s/.*sitting-working on $1: threshold [-0-9.e]* (F1 \([0-9.]*\) on the other rooms)/\1/p" "$tmp/loo.err")
  own=$(awk -F, -v r="$2" '$1 == r { print $9 }' "$tmp/own.csv")
  [ -n "$tuned" ] && awk -v t="$tuned" -v o="$own" 'BEGIN { exit !(t + 1e-6 >= o) }' ||
    { echo "--loo-threshold on $1: F1 $tuned on $2, below its own threshold's $own"; cat "$tmp/loo.err"; exit 1; }
done
# --contributions: a table per affordance, groups as rows, with the mean
# ground-truth score.
"$bin" -q -m "$model" -a sitting-working --contributions "$tmp/office-11" > "$tmp/contrib.txt"
grep -q "^sitting-working: mean w_i \* x_i at the ground-truth poses" "$tmp/contrib.txt" &&
  grep -Eq "^dist +-?[0-9]" "$tmp/contrib.txt" && grep -Eq "^score +-?[0-9]" "$tmp/contrib.txt" ||
  { echo "--contributions table missing:"; cat "$tmp/contrib.txt"; exit 1; }
set +e
"$bin" -q -m "$model" --loo-threshold "$tmp/office-11" >/dev/null 2>&1; [ $? -eq 2 ] || { echo "--loo-threshold with one group should exit 2"; exit 1; }
set -e

mesh=$data/scannet-scene0470_00/scene0470_00_vh_clean_2.labels.ply
if [ ! -f "$mesh" ]; then
  echo "ScanNet scene0470_00 absent under $data: the real-scan part skipped"
  exit 0
fi
mkdir "$tmp/scannet"
ln -s "$(cd "$(dirname "$mesh")" && pwd)/$(basename "$mesh")" "$tmp/scannet/room.ply"
cp data/labels/scannet-scene0470_00.labels.json "$tmp/scannet/labels.json"
"$bin" -q -m "$model" -a sitting-working --csv "$tmp/s.csv" "$tmp/scannet" > /dev/null
# The committed labels hold 28 sitting-working cells (docs/scannet.md).
awk -F, '$2 == "sitting-working" && $5 == 28 { ok = 1 } END { exit !ok }' "$tmp/s.csv" ||
  { echo "ScanNet: expected 28 ground-truth sitting-working cells"; cat "$tmp/s.csv"; exit 1; }
echo "afm-test: office-11 and ScanNet tested"
