// libFuzzer harness for the point-cloud readers: every input goes through
// format detection (AFM_FORMAT_AUTO) and then each reader explicitly, so a
// seed of one format also exercises the others' rejection paths. Any return
// code is fine; crashes, sanitizer reports and leaks are not. A cloud that
// loads is levelled too (afm_cloud_level).
#include "afm/cloud.h"
#include "afm/level.h"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    afm_load_params_t p;
    afm_load_params_default(&p);
    p.max_points = 200000; // keeps each run fast; the limit path is exercised too
    static const afm_format_t formats[] = {AFM_FORMAT_AUTO, AFM_FORMAT_PLY_BINARY_LE, AFM_FORMAT_PCD_BINARY,
                                           AFM_FORMAT_OCTOMAP_BT};
    for (afm_format_t f : formats) {
        afm_cloud_t *c = nullptr;
        int rc = afm_cloud_load_buffer(data, size, "fuzz", f, &p, &c);
        if (rc == 0) {
            // A successful load must honour the cloud contract.
            size_t n = afm_cloud_size(c);
            const float *xyz = afm_cloud_points(c);
            const float *nrm = afm_cloud_normals(c);
            if (n == 0 || n > p.max_points || !xyz)
                std::abort();
            for (size_t i = 0; i < 3 * n; ++i)
                if (!std::isfinite(xyz[i]) || (nrm && !std::isfinite(nrm[i])))
                    std::abort();
            // Labels, when present, are one per point: reading all n lets
            // ASan catch a labels array shorter than the points.
            if (const uint32_t *lab = afm_cloud_labels(c)) {
                volatile uint32_t sum = 0;
                for (size_t i = 0; i < n; ++i)
                    sum = sum + lab[i];
            }
            // Levelling (afm/level.h) any cloud that loads: it finds a
            // floor and keeps every point finite, or says it found none.
            // Small clouds only: its cost is linear in the points, and a
            // few thousand reach every branch.
            if (f == AFM_FORMAT_AUTO && n <= 2048) {
                afm_level_params_t lp;
                afm_level_params_default(&lp);
                lp.iterations = 64; // the candidates' cost, not their number, is what is fuzzed
                afm_level_t l;
                const int lrc = afm_cloud_level(c, &lp, &l);
                if (lrc == AFM_OK) {
                    if (afm_cloud_size(c) != n || !(l.tilt >= 0 && l.tilt <= lp.max_tilt + 1e-9))
                        std::abort();
                    xyz = afm_cloud_points(c);
                    for (size_t i = 0; i < 3 * n; ++i)
                        if (!std::isfinite(xyz[i]))
                            std::abort();
                } else if (lrc != AFM_ENOTFOUND && lrc != AFM_EINVAL) {
                    std::abort(); // EINVAL: the transform would leave float range
                }
            }
            afm_cloud_destroy(c);
        } else if (c != nullptr || rc > 0 || rc == AFM_EINTERNAL) {
            std::abort(); // outputs must stay untouched; EINTERNAL means a bug
        }
    }
    return 0;
}
