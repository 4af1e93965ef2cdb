#!/usr/bin/env bash
# afm-eval: --help, bad usage, and 3-fold cross-validation of a fast learner
# on three small generated kitchens, with its table and CSV; the imbalance
# sweep and the S-SVM's training curve, their CSVs and plots.
set -eu
B=${AFM_BUILD:-build}/bin
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT

"$B/afm-eval" --help | grep "usage: afm-eval" >/dev/null
set +e
"$B/afm-eval" >/dev/null 2>&1; [ $? -eq 2 ] || { echo "no rooms should exit 2"; exit 1; }
"$B/afm-eval" -l nope a b >/dev/null 2>&1; [ $? -eq 2 ] || { echo "bad learner should exit 2"; exit 1; }
set -e

for s in 1 2 3; do "$B/afm-synth" -q --kind kitchen --seed $s --no-pcd --out "$tmp/k$s"; done
"$B/afm-eval" -q -k 3 -a standing-working -l nb-gauss --valid-every 2 --csv "$tmp/r.csv" \
  "$tmp/k1" "$tmp/k2" "$tmp/k3" > "$tmp/out"
cat "$tmp/out"
grep -q "^standing-working *nb-gauss" "$tmp/out"
[ "$(grep -c '^standing-working,nb-gauss,' "$tmp/r.csv")" -eq 3 ] || { echo "expected 3 folds in the CSV"; cat "$tmp/r.csv"; exit 1; }
# Every fold found some of the ground truth: the learner is doing something.
awk -F, 'NR > 1 && $8 == 0 { bad = 1 } END { exit bad }' "$tmp/r.csv" || { echo "a fold found nothing"; cat "$tmp/r.csv"; exit 1; }

# --group-by-parent: two scans of one room (g1) share a fold; 2 folds of
# groups, not 3 of rooms. --train-also: a room that only trains.
mkdir -p "$tmp/g1" "$tmp/g2"
ln -s "$tmp/k1" "$tmp/g1/a"; ln -s "$tmp/k2" "$tmp/g1/b"; ln -s "$tmp/k3" "$tmp/g2/c"
"$B/afm-eval" -q -k 2 --group-by-parent -a standing-working -l nb-gauss --valid-every 2 --csv "$tmp/g.csv" \
  "$tmp/g1/a" "$tmp/g1/b" "$tmp/g2/c" > /dev/null
awk -F, '$2 == "nb-gauss" { t[$3] = $4 } END { exit !(t[0] == 2 && t[1] == 1) }' "$tmp/g.csv" ||
  { echo "--group-by-parent: fold 0 should test g1's 2 rooms and fold 1 g2's one"; cat "$tmp/g.csv"; exit 1; }
# --valid-stratified: of the training rooms k2, l2 (no standing-working)
# and k3, every 2nd validates: l2 when counted together (no positive to
# validate on), k3 when the rooms with positives are counted apart.
"$B/afm-synth" -q --kind living --seed 2 --no-pcd --out "$tmp/l2"
for strat in "" --valid-stratified; do
  "$B/afm-eval" -k 4 --fold 0 -a standing-working -l nb-gauss --valid-every 2 $strat \
    "$tmp/k1" "$tmp/k2" "$tmp/l2" "$tmp/k3" > /dev/null 2> "$tmp/split$strat.err"
done
grep -q "fold 0: trains on 2 rooms .*, validates on $tmp/l2 (0), tests on $tmp/k1" "$tmp/split.err" ||
  { echo "without --valid-stratified l2 should validate:"; grep "fold 0:" "$tmp/split.err"; exit 1; }
grep -q "fold 0: trains on 2 rooms .*, validates on $tmp/k3 ([1-9][0-9]*), tests on $tmp/k1" "$tmp/split--valid-stratified.err" ||
  { echo "with --valid-stratified k3 should validate:"; grep "fold 0:" "$tmp/split--valid-stratified.err"; exit 1; }
set +e
"$B/afm-eval" -q -k 3 --group-by-parent "$tmp/g1/a" "$tmp/g1/b" "$tmp/g2/c" >/dev/null 2>&1
[ $? -eq 2 ] || { echo "3 folds of 2 groups should exit 2"; exit 1; }
set -e
"$B/afm-eval" -q -k 2 --train-also "$tmp/k1" -a standing-working -l nb-gauss --valid-every 2 --csv "$tmp/t.csv" \
  "$tmp/k2" "$tmp/k3" > /dev/null
awk -F, '$2 == "nb-gauss" { n++; if ($4 != 1) bad = 1 } END { exit bad || n != 2 }' "$tmp/t.csv" ||
  { echo "--train-also: 2 folds of one test room each"; cat "$tmp/t.csv"; exit 1; }

# PNG width and height from the IHDR chunk (bytes 16..23, big-endian).
png_size() {
  [ "$(head -c 8 "$1" | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ] || { echo "not a PNG: $1"; return 1; }
  od -An -tu1 -j16 -N8 "$1" | awk '{ printf "%dx%d\n", $1*16777216+$2*65536+$3*256+$4, $5*16777216+$6*65536+$7*256+$8 }'
}

# The imbalance sweep: 2^0, 2^1 and the full ratio for fold 0, one row each,
# then one pooled row each; every row has the header's 18 columns.
"$B/afm-eval" -q -k 3 --fold 0 -a standing-working -l svm-cost -c 1 --valid-every 2 --sweep 1 \
  --plots "$tmp/plots" "$tmp/k1" "$tmp/k2" "$tmp/k3" > "$tmp/sweep.out"
cat "$tmp/sweep.out"
csv=$tmp/plots/sweep.csv
head -n 1 "$csv" | grep -q '^affordance,learner,fold,log2_ratio,full,' || { echo "bad sweep header"; cat "$csv"; exit 1; }
[ "$(grep -c '^standing-working,svm-cost,0,' "$csv")" -eq 3 ] || { echo "expected 3 sweep rows for fold 0"; cat "$csv"; exit 1; }
[ "$(grep -c '^standing-working,svm-cost,all,' "$csv")" -eq 3 ] || { echo "expected 3 pooled sweep rows"; cat "$csv"; exit 1; }
awk -F, '{ if (NF != 18) bad = 1 } END { exit bad }' "$csv" || { echo "a sweep row without 18 fields"; cat "$csv"; exit 1; }
# Ratios 1, 2, then the full one (log2 above 1), flagged as such.
awk -F, '$3 == "0" { r[++n] = $4; f[n] = $5 } END { exit !(n == 3 && r[1] == 0 && r[2] == 1 && r[3] > 1 && f[3] == 1 && f[1] == 0) }' "$csv" \
  || { echo "unexpected sweep ratios"; cat "$csv"; exit 1; }
[ "$(grep -c '^standing-working *svm-cost' "$tmp/sweep.out")" -eq 3 ] || { echo "expected 3 sweep lines in the table"; exit 1; }
[ "$(png_size "$tmp/plots/sweep-standing-working.png")" = "720x460" ] || { echo "bad sweep plot"; exit 1; }

# The S-SVM's training curve: one row per cutting-plane iteration, exactly
# one of them selected, and its plot (two panels, 720 wide).
"$B/afm-eval" -q -k 3 --fold 0 -a standing-working -l ssvm --iterations 3 --valid-every 2 --curve \
  --plots "$tmp/plots" "$tmp/k1" "$tmp/k2" "$tmp/k3" > "$tmp/curve.out"
cat "$tmp/curve.out"
csv=$tmp/plots/curve.csv
head -n 1 "$csv" | grep -q '^affordance,fold,c,iteration,objective,slack,' || { echo "bad curve header"; cat "$csv"; exit 1; }
n=$(grep -c '^standing-working,0,1,' "$csv")
[ "$n" -eq 3 ] || { echo "expected 3 curve rows, got $n"; cat "$csv"; exit 1; }
awk -F, 'NR > 1 { if ($4 != NR - 2) bad = 1; sel += $14 } END { exit bad || sel != 1 }' "$csv" \
  || { echo "curve rows not numbered 0.. or not exactly one selected"; cat "$csv"; exit 1; }
[ "$(png_size "$tmp/plots/curve-standing-working.png")" = "720x720" ] || { echo "bad curve plot: $(png_size "$tmp/plots/curve-standing-working.png")"; exit 1; }

# Bad sweep usage.
set +e
"$B/afm-eval" --sweep 2 -l ssvm "$tmp/k1" "$tmp/k2" >/dev/null 2>&1; [ $? -eq 2 ] || { echo "--sweep with ssvm only should exit 2"; exit 1; }
"$B/afm-eval" --curve -l logreg-f1 "$tmp/k1" "$tmp/k2" >/dev/null 2>&1; [ $? -eq 2 ] || { echo "--curve without ssvm should exit 2"; exit 1; }
"$B/afm-eval" -k 2 --fold 5 "$tmp/k1" "$tmp/k2" >/dev/null 2>&1; [ $? -eq 2 ] || { echo "--fold out of range should exit 2"; exit 1; }
"$B/afm-eval" -k 2 --features x "$tmp/k1" "$tmp/k2" >/dev/null 2>&1; [ $? -eq 2 ] || { echo "bad --features should exit 2"; exit 1; }
"$B/afm-eval" -k 2 --sweep 1 --features choose "$tmp/k1" "$tmp/k2" >/dev/null 2>&1; [ $? -eq 2 ] || { echo "--sweep with choose should exit 2"; exit 1; }

set -e
# --features choose: each fold trains on both maps and says which it kept.
"$B/afm-eval" -k 3 --fold 1 -a standing-working -l logreg-f1 -c 1 --valid-every 2 --features choose \
  --csv "$tmp/c.csv" "$tmp/k1" "$tmp/k2" "$tmp/k3" > "$tmp/out" 2> "$tmp/err"
cat "$tmp/out"
grep -q "^standing-working *logreg-f1+choose" "$tmp/out"
grep -Eq "raw validation F1 [0-9.]+; squares validation F1 [0-9.]+; kept (raw|squares)" "$tmp/err" || { cat "$tmp/err"; exit 1; }
grep -q '^standing-working,logreg-f1+choose,1,' "$tmp/c.csv"

echo "afm-eval: all checks passed"
