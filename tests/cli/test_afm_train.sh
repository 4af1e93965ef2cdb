#!/usr/bin/env bash
# afm-train: --help, bad usage, and a short end-to-end run on three small
# generated rooms: the model it writes loads and holds the affordance.
set -eu
B=${AFM_BUILD:-build}/bin
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT

"$B/afm-train" --help | grep "usage: afm-train" >/dev/null
set +e
"$B/afm-train" >/dev/null 2>&1; [ $? -eq 2 ] || { echo "no --out should exit 2"; exit 1; }
"$B/afm-train" -o "$tmp/m.afm" --learner nope x >/dev/null 2>&1; [ $? -eq 2 ] || { echo "bad learner should exit 2"; exit 1; }
"$B/afm-train" -o "$tmp/m.afm" "$tmp/missing" >/dev/null 2>&1; [ $? -eq 1 ] || { echo "missing room should exit 1"; exit 1; }
"$B/afm-train" -o "$tmp/m.afm" --features cubes x >/dev/null 2>&1; [ $? -eq 2 ] || { echo "bad --features should exit 2"; exit 1; }
set -e

for s in 1 2 3; do "$B/afm-synth" -q --kind kitchen --seed $s --no-pcd --out "$tmp/k$s"; done
"$B/afm-train" -q -a standing-working --iterations 4 --valid-every 3 -o "$tmp/m.afm" "$tmp/k1" "$tmp/k2" "$tmp/k3" > "$tmp/out"
grep -q "standing-working" "$tmp/out"
head -1 "$tmp/m.afm" | grep -q "^afm-model 1$"
grep -q '"name": "standing-working"' "$tmp/m.afm"
grep -q '"learner": "ssvm"' "$tmp/m.afm"

# --features choose trains both maps and keeps one; the model says which,
# and its weight count matches it.
"$B/afm-train" -q -a standing-working -l logreg-f1 -c 1 --features choose --valid-every 3 -o "$tmp/c.afm" \
  "$tmp/k1" "$tmp/k2" "$tmp/k3" > "$tmp/out"
cat "$tmp/out"
grep -Eq "^standing-working +logreg-f1 +(raw|squares) " "$tmp/out"
if grep -q '"squares": 1, "n_features": 6045' "$tmp/c.afm"; then grep -q "squares" "$tmp/out"
else grep -q '"squares": 0, "n_features": 3030' "$tmp/c.afm"; grep -q " raw " "$tmp/out"; fi

# One recipe per affordance: --base keeps the affordances not trained now,
# --group-by-parent validates a parent directory's rooms together (k3
# alone here: the 2nd group), --train-also rooms only ever train.
"$B/afm-train" -q -a standing-working -a sitting-working -l logreg-f1 -c 1 --valid-every 3 -o "$tmp/base.afm" \
  "$tmp/k1" "$tmp/k2" "$tmp/k3" > /dev/null
mkdir -p "$tmp/g1" "$tmp/g2"
ln -s "$tmp/k1" "$tmp/g1/k1"; ln -s "$tmp/k2" "$tmp/g1/k2"; ln -s "$tmp/k3" "$tmp/g2/k3"
"$B/afm-train" -a sitting-working -l logreg-f1 -c 2 --group-by-parent --valid-every 2 --valid-stratified \
  --base "$tmp/base.afm" --train-also "$tmp/k2" -o "$tmp/m2.afm" "$tmp/g1/k1" "$tmp/g1/k2" "$tmp/g2/k3" \
  > /dev/null 2> "$tmp/err"
grep -q "sitting-working with logreg-f1: 3 training rooms .*, 1 validation" "$tmp/err" || { cat "$tmp/err"; exit 1; }
[ "$(grep -c '"name": ' "$tmp/m2.afm")" -eq 2 ] || { echo "--base should keep standing-working"; exit 1; }
grep -q '"c": 2' "$tmp/m2.afm"   # sitting-working trained now
grep -q '"c": 1' "$tmp/m2.afm"   # standing-working kept from the base
set +e
"$B/afm-train" -q -o "$tmp/x.afm" --base "$tmp/missing.afm" "$tmp/k1" 2> "$tmp/err"; rc=$?
set -e
[ $rc -eq 1 ] && grep -q "base" "$tmp/err" || { echo "a missing --base should exit 1 naming it"; exit 1; }
echo "afm-train: ok"
