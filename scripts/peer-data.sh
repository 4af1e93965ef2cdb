#!/usr/bin/env bash
# The learner benchmarks' peer data (issue #16): ../shared/tools/gen_imbalanced.py
# writes 1 M rows of 30 features at 1 000 negatives per positive, seed 1 to
# train, 2 to validate, 3 to test, for the gauss and mixture kinds, into
# $BUILD/peer/KIND_sSEED.svm. Skips what exists; says so and exits 0 when
# the generator or numpy is missing (bench_peer_set then skips too).
set -eu
BUILD=${BUILD:-build}
GEN=${AFM_SHARED:-../shared}/tools/gen_imbalanced.py
out=$BUILD/peer
if [ ! -f "$GEN" ] || ! python3 -c 'import numpy' 2>/dev/null; then
  echo "peer-data: no $GEN or no numpy: the peer-set benchmarks skip" >&2
  exit 0
fi
mkdir -p "$out"
for kind in ${KINDS:-gauss mixture}; do
  for seed in 1 2 3; do
    f=$out/${kind}_s$seed
    [ -s "$f.svm" ] && continue
    echo "peer-data: $f.svm"
    python3 "$GEN" --n 1000000 --d 30 --ratio 1000 --kind "$kind" --seed "$seed" --out "$f" > /dev/null
    rm -f "$f.npz"
  done
done
