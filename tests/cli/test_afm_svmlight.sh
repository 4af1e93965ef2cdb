#!/usr/bin/env bash
# afm-train --svmlight and afm-predict: --help, bad usage, an SVM-light
# error naming its line, and an imbalanced Gaussian set (1 % positives,
# written here with awk) trained to a certified gap, saved, scored on a
# second draw at the model's and at a validation-tuned threshold.
set -eu
train=${AFM_BUILD:-build}/bin/afm-train
predict=${AFM_BUILD:-build}/bin/afm-predict
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT

"$train" --help | grep -q -- "--svmlight FILE"
"$predict" --help | grep -q "usage: afm-predict"
# rows, seed: label, then 5 features; positives shifted by 2.5 in the first two.
gen() {
  awk -v n="$1" -v seed="$2" 'BEGIN { srand(seed);
    for (i = 0; i < n; i++) {
      pos = (i % 100 == 0); printf "%s", pos ? "+1" : "-1";
      for (j = 1; j <= 5; j++) {
        g = sqrt(-2 * log(1 - rand())) * cos(6.283185307 * rand());
        if (pos && j <= 2) g += 2.5;
        printf " %d:%.5f", j, g;
      }
      printf "\n";
    } }'
}
gen 20000 1 > "$tmp/train.svm"
gen 20000 2 > "$tmp/valid.svm"
gen 20000 3 > "$tmp/test.svm"

set +e
"$train" --svmlight "$tmp/train.svm" >/dev/null 2>&1; [ $? -eq 2 ] || { echo "no --out should exit 2"; exit 1; }
"$train" --svmlight "$tmp/train.svm" -c 1,2 -o "$tmp/m" >/dev/null 2>&1; [ $? -eq 2 ] || { echo "two C should exit 2"; exit 1; }
"$train" --svmlight "$tmp/train.svm" -o "$tmp/m" some-room >/dev/null 2>&1; [ $? -eq 2 ] || { echo "a room should exit 2"; exit 1; }
"$train" --valid "$tmp/valid.svm" -o "$tmp/m" some-room >/dev/null 2>&1; [ $? -eq 2 ] || { echo "--valid without --svmlight should exit 2"; exit 1; }
"$train" --svmlight "$tmp/train.svm" -e -1 -o "$tmp/m" >/dev/null 2>&1; [ $? -eq 2 ] || { echo "negative epsilon should exit 2"; exit 1; }
"$predict" "$tmp/m" >/dev/null 2>&1; [ $? -eq 2 ] || { echo "afm-predict without FILE should exit 2"; exit 1; }
printf '+1 1:2\n-1 3:1 2:4\n' > "$tmp/bad.svm"
msg=$("$train" -q --svmlight "$tmp/bad.svm" -o "$tmp/m" 2>&1); rc=$?
[ $rc -eq 1 ] && echo "$msg" | grep -q "bad.svm:2: feature indices must be ascending, found '2:4'" ||
  { echo "a bad file: $rc $msg"; exit 1; }
[ ! -e "$tmp/m" ] || { echo "a failed training wrote a model"; exit 1; }
msg=$("$predict" -q "$tmp/bad.svm" "$tmp/test.svm" 2>&1); rc=$?
[ $rc -eq 1 ] && echo "$msg" | grep -q "an afm-linear model file" || { echo "a bad model: $rc $msg"; exit 1; }
set -e

"$train" --svmlight "$tmp/train.svm" -c 1000 --valid "$tmp/valid.svm" -o "$tmp/m.lin" > "$tmp/out" 2> "$tmp/log"
grep -q "read .*train.svm: 20000 rows (200 positive), 5 features" "$tmp/log"
grep -q "iteration    0" "$tmp/log"
grep -q "converged" "$tmp/out"
head -1 "$tmp/m.lin" | grep -qx "afm-linear 1"
"$predict" -q --threshold 0 "$tmp/m.lin" "$tmp/test.svm" > "$tmp/own"
"$predict" -q "$tmp/m.lin" "$tmp/test.svm" > "$tmp/tuned"
"$predict" -q --valid "$tmp/valid.svm" --scores "$tmp/scores" "$tmp/m.lin" "$tmp/test.svm" > "$tmp/both"
f1() { sed -n 's/.* F1 \([0-9.]*\) .*/\1/p' "$1" | head -1; }
cat "$tmp/out" "$tmp/own" "$tmp/tuned"
# 2.5 standard deviations in two dimensions at 1:99: a linear score reaches
# F1 ~0.6; predicting everything positive 0.02.
awk -v a="$(f1 "$tmp/own")" -v b="$(f1 "$tmp/tuned")" 'BEGIN { exit !(a > 0.4 && b > 0.45) }' ||
  { echo "F1 too low: own $(f1 "$tmp/own"), tuned $(f1 "$tmp/tuned")"; exit 1; }
[ "$(wc -l < "$tmp/scores")" -eq 20000 ]
grep -q "(tuned on --valid)" "$tmp/both"
echo "afm-svmlight: ok"
