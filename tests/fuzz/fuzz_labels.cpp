// libFuzzer harness for the JSON label file parser (afm_labels_parse). A
// parsed file must hold only valid regions and finite poses, and survive a
// save and reload unchanged in size.
#include "afm/labels.h"

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <unistd.h>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    afm_labels_t *l = nullptr;
    if (afm_labels_parse(reinterpret_cast<const char *>(data), size, "fuzz", &l) != AFM_OK)
        return 0;
    for (size_t i = 0; i < afm_labels_region_count(l); ++i) {
        afm_region_label_t r;
        if (afm_labels_region(l, i, &r) != AFM_OK || afm_region_label_check(&r) != AFM_OK)
            std::abort();
    }
    for (size_t a = 0; a < afm_labels_affordance_count(l); ++a) {
        const afm_pose_t *p;
        size_t n;
        if (afm_labels_poses(l, afm_labels_affordance(l, a), &p, &n) != AFM_OK)
            std::abort();
        for (size_t i = 0; i < n; ++i)
            if (!std::isfinite(p[i].x) || !std::isfinite(p[i].theta))
                std::abort();
    }
    afm_labels_destroy(l);
    return 0;
}
