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
