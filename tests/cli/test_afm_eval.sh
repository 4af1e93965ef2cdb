#!/usr/bin/env bash
# afm-eval: --help, bad usage, and 3-fold cross-validation of a fast learner
# on three small generated kitchens, with its table and CSV.
set -eu
B=${AFM_BUILD:-build}/bin
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT

"$B/afm-eval" --help | grep -q "usage: afm-eval"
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
