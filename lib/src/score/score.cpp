// afm_score_features and afm_score_poses: the canonical linear score
// (afm/score.h), and the threaded driver that scores every pose of an
// iterator row by row.
#include "score/score_impl.h"

#include "afm/score.h"
#include "common/internal.h"

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <cstring>
#include <string>
#include <cmath>
#include <system_error>
#include <thread>

using afm::fail;

namespace afm {
namespace score {

Box box_of(const afm_pose_iter &it, int iy0, int iy1) {
    const afm_scene_info_t &g = it.scene->info;
    int lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
    for (const features::PoseKernel &k : it.kernels)
        for (int a = 1; a < 3; ++a) {
            lo[a] = std::min(lo[a], k.lo[a]);
            hi[a] = std::max(hi[a], k.hi[a]);
        }
    Box b;
    b.y0 = std::max(0, it.first[1] + iy0 + lo[1]);
    b.y1 = std::min(g.ny - 1, it.first[1] + iy1 + hi[1]);
    if (it.z_cells.empty()) // no pose: an empty box
        return Box{0, -1, 0, -1};
    b.z0 = std::max(0, it.z_cells.front() + lo[2]);
    b.z1 = std::min(g.nz - 1, it.z_cells.back() + hi[2]);
    return b;
}

Box box_union(const Box &a, const Box &b) {
    return Box{std::min(a.y0, b.y0), std::max(a.y1, b.y1), std::min(a.z0, b.z0), std::max(a.z1, b.z1)};
}

namespace {

// Calls fn(first, count) for each contiguous run of voxels of the box: one
// per slice, since a slice's rows y0..y1 are consecutive in memory.
template <typename Fn> void for_each_run(const afm_scene &s, const Box &b, Fn &&fn) {
    if (b.y0 > b.y1 || b.z0 > b.z1)
        return;
    const size_t run = static_cast<size_t>(s.info.nx) * static_cast<size_t>(b.y1 - b.y0 + 1);
    for (int z = b.z0; z <= b.z1; ++z)
        fn(s.index(0, b.y0, z), run);
}

// Channels::live inside the box: per row, the distance to the next voxel
// with a nonzero normal gives the 16- and 32-voxel patches; OR-ing 1 to 4
// rows of the 16-voxel bit gives the taller ones. Patch rows past the box's
// last are never read (box_of covers every row a block reads).
std::unique_ptr<uint8_t[]> live_patches(const afm_scene &s, const Box &b, const Channels &c) {
    const int nx = s.info.nx;
    std::unique_ptr<uint8_t[]> live(new uint8_t[s.occupancy.size()]);
    if (b.y0 > b.y1 || b.z0 > b.z1)
        return live;
    std::vector<uint8_t> wide(static_cast<size_t>(nx) * (b.y1 - b.y0 + 1)); // bit 0: 16 voxels, bit 1: 32
    for (int z = b.z0; z <= b.z1; ++z) {
        for (int y = b.y0; y <= b.y1; ++y) {
            const size_t row = s.index(0, y, z);
            uint8_t *w = wide.data() + static_cast<size_t>(y - b.y0) * nx;
            int next = 1 << 20; // the nearest x at or after this one with a normal
            for (int x = nx - 1; x >= 0; --x) {
                const size_t v = row + x;
                if (c.nx[v] != 0.0f || c.ny[v] != 0.0f || c.nz[v] != 0.0f)
                    next = x;
                w[x] = static_cast<uint8_t>((next - x < 16 ? 1 : 0) | (next - x < 32 ? 2 : 0));
            }
        }
        for (int y = b.y0; y <= b.y1; ++y) {
            const uint8_t *w = wide.data() + static_cast<size_t>(y - b.y0) * nx;
            uint8_t *out = live.get() + s.index(0, y, z);
            for (int x = 0; x < nx; ++x) {
                uint8_t bits = (w[x] & 2) ? 1u << patch_bit(32, 1) : 0;
                bool any = false;
                for (int rows = 1; rows <= 4; ++rows) {
                    const int yy = y + rows - 1;
                    any = any || (yy <= b.y1 && (w[static_cast<size_t>(rows - 1) * nx + x] & 1));
                    if (any)
                        bits |= static_cast<uint8_t>(1u << patch_bit(16, rows));
                }
                out[x] = bits;
            }
        }
    }
    return live;
}

// Rows iy in [y0, y1] of one heading (y0 > y1: none).
struct RowSpan {
    int y0, y1;
};

// Per heading, the rows a job scores: every row, or a masked job's first
// to last row with a mark.
std::vector<RowSpan> rows_to_score(const Job &j) {
    const int NX = j.it->dims[0], NY = j.it->dims[1], NT = j.it->dims[3];
    std::vector<RowSpan> out(static_cast<size_t>(NT), RowSpan{0, NY - 1});
    if (!j.mask)
        return out;
    for (int t = 0; t < NT; ++t) {
        RowSpan &r = out[static_cast<size_t>(t)];
        r = RowSpan{NY, -1};
        for (int y = 0; y < NY; ++y)
            if (std::memchr(j.mask + (static_cast<size_t>(t) * NY + y) * NX, 1, static_cast<size_t>(NX))) {
                r.y0 = std::min(r.y0, y);
                r.y1 = y;
            }
    }
    return out;
}

// The spans [x0, x1) to score so that every pose marked in rows iy .. iy +
// rows - 1 of heading t of a masked job is in one: the marks' runs, with
// gaps narrower than `gap` poses (a vector block) bridged, since scoring
// them costs no more than starting another block. Empty when none is
// marked.
void marked_spans(const Job &j, int t, int iy, int rows, int gap, std::vector<std::pair<int, int>> &spans) {
    const int NX = j.it->dims[0], NY = j.it->dims[1];
    spans.clear();
    int x = 0;
    const auto marked = [&](int xx) {
        for (int y = iy; y < iy + rows; ++y)
            if (j.mask[(static_cast<size_t>(t) * NY + y) * NX + xx])
                return true;
        return false;
    };
    while (x < NX) {
        while (x < NX && !marked(x))
            ++x;
        if (x == NX)
            break;
        const int x0 = x;
        int last = x; // the last marked pose of this span
        for (++x; x < NX && x - last < gap; ++x)
            if (marked(x))
                last = x;
        spans.emplace_back(x0, last + 1);
        x = last + 1;
    }
}

} // namespace

Channels channels_of(const afm_scene &s, const Box &box, bool squares) {
    const size_t n = s.occupancy.size();
    Channels c;
    c.box = box;
    c.dt = s.distance.data();
    c.oc.reset(new float[n]);
    c.nx.reset(new float[n]);
    c.ny.reset(new float[n]);
    c.nz.reset(new float[n]);
    for_each_run(s, box, [&](size_t first, size_t count) {
        for (size_t v = first; v < first + count; ++v) {
            c.oc[v] = s.occupancy[v] ? 1.0f : 0.0f;
            c.nx[v] = s.normals[3 * v];
            c.ny[v] = s.normals[3 * v + 1];
            c.nz[v] = s.normals[3 * v + 2];
        }
    });
    if (squares) {
        c.d2.reset(new float[n]);
        c.nz2.reset(new float[n]);
        for_each_run(s, box, [&](size_t first, size_t count) {
            for (size_t v = first; v < first + count; ++v) {
                c.d2[v] = c.dt[v] * c.dt[v];
                c.nz2[v] = c.nz[v] * c.nz[v];
            }
        });
    }
    c.live = live_patches(s, box, c);
    return c;
}

void rotate_normals(const afm_scene &sc, const Channels &ch, const Box &box, float c, float s, float *rx, float *ry,
                    float *rx2, float *ry2) {
    for_each_run(sc, box, [&](size_t first, size_t count) {
        for (size_t v = first; v < first + count; ++v) {
            rx[v] = c * ch.nx[v] + s * ch.ny[v];
            ry[v] = -s * ch.nx[v] + c * ch.ny[v];
        }
        if (rx2)
            for (size_t v = first; v < first + count; ++v) {
                rx2[v] = rx[v] * rx[v];
                ry2[v] = ry[v] * ry[v];
            }
    });
}

void score_jobs(const afm_scene &scene, const std::vector<Job> &jobs, int nthreads, uint64_t *macs) {
    if (macs)
        *macs = 0;
    // Group jobs by θ grid: jobs of one group share every heading's rotation.
    std::vector<std::vector<const Job *>> groups;
    for (const Job &j : jobs) {
        if (j.it->count == 0)
            continue;
        bool placed = false;
        for (auto &g : groups)
            if (g.front()->it->theta == j.it->theta) {
                g.push_back(&j);
                placed = true;
                break;
            }
        if (!placed)
            groups.push_back({&j});
    }
    if (groups.empty())
        return;
    // The rows each job scores per heading, and the voxels they read: the
    // channels are filled, and each heading's normals rotated, only there
    // (a small change rescores a band of rows; the room is many more).
    std::vector<std::vector<RowSpan>> spans(jobs.size());
    std::vector<std::pair<size_t, int>> items; // (group, heading) with rows to score
    std::vector<Box> item_box;                 // the voxels an item reads
    const Box none{scene.info.ny, -1, scene.info.nz, -1};
    Box box = none;
    for (size_t g = 0; g < groups.size(); ++g) {
        for (const Job *j : groups[g])
            spans[static_cast<size_t>(j - jobs.data())] = rows_to_score(*j);
        for (int t = 0; t < groups[g].front()->it->dims[3]; ++t) {
            Box b = none;
            for (const Job *j : groups[g]) {
                const RowSpan &r = spans[static_cast<size_t>(j - jobs.data())][static_cast<size_t>(t)];
                if (r.y0 <= r.y1)
                    b = box_union(b, box_of(*j->it, r.y0, r.y1));
            }
            if (b.y0 > b.y1)
                continue; // no job scores this heading
            items.emplace_back(g, t);
            item_box.push_back(b);
            box = box_union(box, b);
        }
    }
    if (items.empty())
        return;
    // Squared channels are filled for the groups whose jobs need them.
    std::vector<char> group_squares(groups.size(), 0);
    for (size_t g = 0; g < groups.size(); ++g)
        for (const Job *j : groups[g])
            group_squares[g] = group_squares[g] || j->it->layout.squares;
    const bool any_squares = std::find(group_squares.begin(), group_squares.end(), 1) != group_squares.end();
    const Channels ch = channels_of(scene, box, any_squares);
    const Engine eng = engine();
    const bool simd = eng != Engine::portable;
    const size_t nvox = scene.occupancy.size();
    std::atomic<size_t> next{0};
    std::atomic<bool> failed{false};
    std::atomic<uint64_t> macs_done{0};
    auto worker = [&] {
        uint64_t my_macs = 0;
        try {
            std::unique_ptr<float[]> rx, ry, rx2, ry2;
            std::vector<std::pair<int, int>> x_spans;
            if (simd) {
                rx.reset(new float[nvox]);
                ry.reset(new float[nvox]);
                if (any_squares) {
                    rx2.reset(new float[nvox]);
                    ry2.reset(new float[nvox]);
                }
            }
            for (size_t i; !failed && (i = next.fetch_add(1)) < items.size();) {
                const auto &group = groups[items[i].first];
                const int t = items[i].second;
                const features::PoseKernel &k = group.front()->it->kernels[t];
                const bool sq = group_squares[items[i].first];
                if (simd)
                    rotate_normals(scene, ch, item_box[i], k.cos_t, k.sin_t, rx.get(), ry.get(),
                                   sq ? rx2.get() : nullptr, sq ? ry2.get() : nullptr);
                for (const Job *j : group) {
                    const RowSpan &span = spans[static_cast<size_t>(j - jobs.data())][static_cast<size_t>(t)];
                    for (int iy = span.y0, done; iy <= span.y1; iy += done) {
                        const int left = span.y1 + 1 - iy; // never past the span: the channels end there
                        x_spans.assign(1, {0, j->it->dims[0]});
                        // An engine scores at most kMaxRows rows, and as many for
                        // every span of them (the count depends on `left` alone):
                        // the spans of kMaxRows rows serve whichever it does.
                        if (j->mask)
                            marked_spans(*j, t, iy, std::min(left, kMaxRows), kBlockGap, x_spans);
                        done = std::min(left, kMaxRows); // when nothing is marked in these rows
                        for (const auto &x : x_spans) {
                            uint64_t *count = macs ? &my_macs : nullptr;
                            const Row r{j->it, &ch, rx.get(), ry.get(), rx2.get(), ry2.get(), j->w, j->b, t, iy,
                                        j->out, x.first, x.second, count};
                            if (eng == Engine::avx512)
                                done = score_rows_avx512(r, left);
                            else if (eng == Engine::avx2)
                                done = score_rows_avx2(r, left);
                            else {
                                score_row_portable(r);
                                done = 1;
                            }
                        }
                    }
                }
            }
        } catch (...) { // only allocation can fail in here
            failed = true;
        }
        macs_done += my_macs;
    };
    int n = nthreads > 0 ? nthreads : static_cast<int>(std::thread::hardware_concurrency());
    n = std::max(1, std::min<int>(n, static_cast<int>(items.size())));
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
        fail(AFM_ENOMEM, "scoring poses: out of memory");
    if (macs)
        *macs = macs_done;
}

Engine engine() {
    static const Engine e = [] {
        const char *want = std::getenv("AFM_SCORE_ENGINE");
        const std::string w = want ? want : "";
        if (w == "portable")
            return Engine::portable;
        if (avx512_available() && w != "avx2")
            return Engine::avx512;
        return avx2_available() ? Engine::avx2 : Engine::portable;
    }();
    return e;
}

void score_one(const Row &r, int ix, int iz, std::vector<float> &scratch) {
    const afm_pose_iter &it = *r.it;
    scratch.resize(static_cast<size_t>(it.layout.n_features));
    const int t3[3] = {it.first[0] + ix, it.first[1] + r.iy, it.z_cells[iz]};
    features::gather(*it.scene, t3, it.kernels[r.t], it.layout, scratch.data());
    r.out[pose_index(it, ix, r.iy, iz, r.t)] = afm_score_features(r.w, r.b, scratch.data(), it.layout.n_features);
    if (r.macs)
        *r.macs += static_cast<uint64_t>(it.layout.n_features);
}

void score_row_portable(const Row &r) {
    std::vector<float> scratch;
    for (int iz = 0; iz < r.it->dims[2]; ++iz)
        for (int ix = r.x0; ix < r.x1; ++ix)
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

const char *afm_score_engine(void) {
    switch (afm::score::engine()) {
    case afm::score::Engine::avx512: return "avx512";
    case afm::score::Engine::avx2: return "avx2";
    default: return "portable";
    }
}

int afm_score_poses(const afm_pose_iter_t *it, const float *w, float b, int nthreads, float *out) {
    return afm::guard([&] {
        if (!it || !w || !out)
            fail(AFM_EINVAL, "afm_score_poses: NULL argument");
        if (!std::isfinite(b))
            fail(AFM_EINVAL, "afm_score_poses: bias is not finite");
        // The engines skip w · 0 terms, which a non-finite weight would make NaN.
        for (int i = 0; i < it->layout.n_features; ++i)
            if (!std::isfinite(w[i]))
                fail(AFM_EINVAL, "afm_score_poses: weight %d is not finite", i);
        afm::score::score_jobs(*it->scene, {afm::score::Job{it, w, b, out}}, nthreads);
    });
}

} // extern "C"
