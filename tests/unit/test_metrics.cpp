// The thesis's matching rule (learn/metrics.h) on hand-made grids, and what
// a don't-care pose does to it.
#include "learn/metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace {

// A grid of 3 x 1 cells, 2 torso heights, 12 headings (30 degrees apart).
constexpr int kDims[4] = {3, 1, 2, 12};

size_t index_of(int ix, int iz, int t) { return (static_cast<size_t>(ix) * kDims[2] + iz) * kDims[3] + t; }

struct Grid {
    std::vector<float> scores = std::vector<float>(3 * 2 * 12, -1.0f);
    std::vector<uint8_t> positive = std::vector<uint8_t>(3 * 2 * 12, 0);
    std::vector<uint8_t> ignore = std::vector<uint8_t>(3 * 2 * 12, 0);
};

TEST(Metrics, ThesisRuleMaxesOverZAndMatchesWithinThirtyDegrees) {
    Grid g;
    g.positive[index_of(0, 1, 3)] = 1;   // truth at cell 0, heading 3, upper z
    g.scores[index_of(0, 0, 4)] = 1.0f;  // predicted one heading off, other z: right
    g.scores[index_of(1, 0, 0)] = 1.0f;  // predicted where no one is: wrong
    const afm::learn::Counts c = afm::learn::evaluate(kDims, g.scores.data(), g.positive.data(), 0.0f, M_PI / 6);
    EXPECT_EQ(c.cells, 36u);
    EXPECT_EQ(c.predicted, 2u);
    EXPECT_EQ(c.tp, 1u);
    EXPECT_EQ(c.truth, 1u);
    EXPECT_EQ(c.found, 1u);
    EXPECT_DOUBLE_EQ(c.f1(), 2 * 0.5 * 1.0 / 1.5);
}

TEST(Metrics, APredictionAtADontCarePlaceIsNeitherRightNorWrong) {
    Grid g;
    g.positive[index_of(0, 1, 3)] = 1;
    g.scores[index_of(0, 0, 3)] = 1.0f;   // right
    g.scores[index_of(1, 0, 0)] = 1.0f;   // at a don't-care pose one heading away: not counted
    g.ignore[index_of(1, 1, 11)] = 1;
    g.scores[index_of(2, 0, 6)] = 1.0f;   // don't-care two headings away (60 degrees): wrong
    g.ignore[index_of(2, 0, 8)] = 1;
    const afm::learn::Counts with =
        afm::learn::evaluate(kDims, g.scores.data(), g.positive.data(), 0.0f, M_PI / 6, g.ignore.data());
    EXPECT_EQ(with.predicted, 2u);
    EXPECT_EQ(with.tp, 1u);
    EXPECT_EQ(with.found, 1u);
    const afm::learn::Counts without =
        afm::learn::evaluate(kDims, g.scores.data(), g.positive.data(), 0.0f, M_PI / 6);
    EXPECT_EQ(without.predicted, 3u);
    EXPECT_EQ(without.tp, 1u);
    // A don't-care pose next to the truth changes nothing there.
    g.ignore[index_of(0, 0, 3)] = 1;
    const afm::learn::Counts again =
        afm::learn::evaluate(kDims, g.scores.data(), g.positive.data(), 0.0f, M_PI / 6, g.ignore.data());
    EXPECT_EQ(again.tp, 1u);
    EXPECT_EQ(again.predicted, 2u);
}

} // namespace
