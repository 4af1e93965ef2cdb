// Error codes, error details and the log callback.
#include "afm/common.h"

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
