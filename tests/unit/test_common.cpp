// Error codes, error details and the log callback; the library's one
// seeded generator (common/splitmix64.h), whose streams the committed
// models and rooms depend on.
#include "afm/common.h"
#include "common/splitmix64.h"

#include <gtest/gtest.h>

#include <cstring>

TEST(Common, StrerrorKnowsEveryCode) {
    for (int c = AFM_EINTERNAL; c <= AFM_OK; ++c)
        EXPECT_STRNE(afm_strerror(c), "unknown error") << c;
    EXPECT_STREQ(afm_strerror(-1000), "unknown error");
}

TEST(Common, VersionMatchesMacros) {
    char want[32];
    std::snprintf(want, sizeof want, "%d.%d.%d", AFM_VERSION_MAJOR, AFM_VERSION_MINOR, AFM_VERSION_PATCH);
    EXPECT_STREQ(afm_version(), want);
}

// The published splitmix64 outputs from state 0, and the helpers built on
// it: a changed bit here would change every seeded result of the library.
TEST(Common, SplitMix64IsTheReferenceStream) {
    afm::SplitMix64 rng(0);
    EXPECT_EQ(rng.next(), 0xe220a8397b1dcdafull);
    EXPECT_EQ(rng.next(), 0x6e789e6aa1b965f4ull);
    EXPECT_EQ(rng.next(), 0x06c45d188009454full);
    uint64_t state = 1234567;
    EXPECT_EQ(afm::splitmix64_mix(1234567), 0x599ed017fb08fc85ull);
    EXPECT_EQ(afm::splitmix64(state), 0x599ed017fb08fc85ull);
    EXPECT_EQ(state, 1234567 + 0x9e3779b97f4a7c15ull);
    EXPECT_EQ(afm::SplitMix64(1234567).uniform(), static_cast<double>(0x599ed017fb08fc85ull >> 11) * 0x1.0p-53);
    EXPECT_EQ(afm::SplitMix64(1234567).below(7), 0x599ed017fb08fc85ull % 7);
    EXPECT_EQ(afm::unit53(~0ull), 1.0 - 0x1.0p-53);
}
