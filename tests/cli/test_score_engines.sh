#!/usr/bin/env bash
# The unit run covers the engine this CPU picks (afm_score_engine()); this
# reruns the scorer's and the map's bit-exactness tests under each lesser
# engine (AFM_SCORE_ENGINE), so that AVX-512, AVX2 and portable builds all
# stay identical to the per-pose definition.
set -euo pipefail
unit=${AFM_BUILD:-build}/tests/afm-unit
filter='Score.*:Map.VolumeIsTheMaxOverZOfEveryPoseScoredOneByOne:Map.ThreadCountDoesNotChangeAnyBit:Map.RegionUpdateEqualsFullRecompute:Map.RegionIsABlockOfTheWholeMap'
for engine in avx2 portable; do
  echo "== AFM_SCORE_ENGINE=$engine"
  AFM_SCORE_ENGINE=$engine "$unit" --gtest_color=no --gtest_filter="$filter" | tail -n 3
done
