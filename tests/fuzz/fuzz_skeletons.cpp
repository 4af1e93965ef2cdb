// libFuzzer harness for the skeleton template text parser
// (afm_skeleton_parse): parsed templates must be finite with the torso at the
// origin.
#include "afm/body.h"

#include <cmath>
#include <cstdint>
#include <cstdlib>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    afm_skeleton_t t[8];
    int n = -1;
    if (afm_skeleton_parse(reinterpret_cast<const char *>(data), size, "fuzz", t, 8, &n) != AFM_OK)
        return 0;
    if (n < 0 || n > 8)
        std::abort();
    for (int i = 0; i < n; ++i) {
        if (!std::isfinite(t[i].torso_height) || t[i].joints[AFM_JOINT_TORSO][0] != 0.0f)
            std::abort();
        for (int j = 0; j < AFM_JOINT_COUNT; ++j)
            for (int a = 0; a < 3; ++a)
                if (!std::isfinite(t[i].joints[j][a]))
                    std::abort();
    }
    return 0;
}
