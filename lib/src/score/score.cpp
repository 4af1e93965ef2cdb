// afm_score_features and afm_score_poses: the canonical linear score
// (afm/score.h), and the threaded driver that scores every pose of an
// iterator row by row.
#include "score/score_impl.h"

#include "afm/score.h"
#include "common/internal.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <system_error>
#include <thread>

using afm::fail;

namespace afm {
namespace score {

Channels channels_of(const afm_scene &s) {
    const size_t n = s.occupancy.size();
    Channels c;
    c.dt = s.distance;
    c.oc.resize(n);
    c.nx.resize(n);
    c.ny.resize(n);
    c.nz.resize(n);
    for (size_t v = 0; v < n; ++v) {
        c.oc[v] = s.occupancy[v] ? 1.0f : 0.0f;
        c.nx[v] = s.normals[3 * v];
        c.ny[v] = s.normals[3 * v + 1];
        c.nz[v] = s.normals[3 * v + 2];
    }
    return c;
}

void rotate_normals(const Channels &ch, float c, float s, std::vector<float> &rx, std::vector<float> &ry) {
    const size_t n = ch.nx.size();
    rx.resize(n);
    ry.resize(n);
    for (size_t v = 0; v < n; ++v) {
        rx[v] = c * ch.nx[v] + s * ch.ny[v];
        ry[v] = -s * ch.nx[v] + c * ch.ny[v];
    }
}

void score_one(const Row &r, int ix, int iz, std::vector<float> &scratch) {
    const afm_pose_iter &it = *r.it;
    scratch.resize(static_cast<size_t>(it.layout.n_features));
    const int t3[3] = {it.first[0] + ix, it.first[1] + r.iy, it.first[2] + iz};
    features::gather(*it.scene, t3, it.kernels[r.t], it.layout, scratch.data());
    r.out[pose_index(it, ix, r.iy, iz, r.t)] = afm_score_features(r.w, r.b, scratch.data(), it.layout.n_features);
}

void score_row_portable(const Row &r) {
    std::vector<float> scratch;
    for (int iz = 0; iz < r.it->dims[2]; ++iz)
        for (int ix = 0; ix < r.it->dims[0]; ++ix)
            score_one(r, ix, iz, scratch);
}

} // namespace score
} // namespace afm

extern "C" {

float afm_score_features(const float *w, float b, const float *x, int n) {
    float a[4] = {0.0f, 0.0f, 0.0f, 0.0f};
    for (int i = 0; i < n; ++i)
        a[i & 3] = std::fmaf(w[i], x[i], a[i & 3]);
    return ((a[0] + a[1]) + (a[2] + a[3])) + b;
}

const char *afm_score_engine(void) { return afm::score::avx2_available() ? "avx2" : "portable"; }

int afm_score_poses(const afm_pose_iter_t *it, const float *w, float b, int nthreads, float *out) {
    return afm::guard([&] {
        if (!it || !w || !out)
            fail(AFM_EINVAL, "afm_score_poses: NULL argument");
        if (!std::isfinite(b))
            fail(AFM_EINVAL, "afm_score_poses: bias is not finite");
        if (it->count == 0)
            return;
        const afm::score::Channels ch = afm::score::channels_of(*it->scene);
        const bool simd = afm::score::avx2_available();
        // Work items are headings, handed out in order; each pose is computed
        // by exactly one item, so the thread count cannot matter.
        const int items = it->dims[3];
        std::atomic<int> next{0};
        std::atomic<bool> failed{false};
        auto worker = [&] {
            try {
                std::vector<float> rx, ry;
                for (int t; !failed && (t = next.fetch_add(1)) < items;) {
                    if (simd)
                        afm::score::rotate_normals(ch, it->kernels[t].cos_t, it->kernels[t].sin_t, rx, ry);
                    for (int iy = 0; iy < it->dims[1]; ++iy) {
                        afm::score::Row r{it, &ch, rx.data(), ry.data(), w, b, t, iy, out};
                        if (simd)
                            afm::score::score_row_avx2(r);
                        else
                            afm::score::score_row_portable(r);
                    }
                }
            } catch (...) { // only allocation can fail in here
                failed = true;
            }
        };
        int n = nthreads > 0 ? nthreads : static_cast<int>(std::thread::hardware_concurrency());
        n = std::max(1, std::min(n, items));
        std::vector<std::thread> pool;
        try {
            for (int i = 1; i < n; ++i)
                pool.emplace_back(worker);
        } catch (const std::system_error &) {
            // Fewer threads than asked: the remaining ones share the work.
        }
        worker();
        for (std::thread &th : pool)
            th.join();
        if (failed)
            fail(AFM_ENOMEM, "afm_score_poses: out of memory");
    });
}

} // extern "C"
