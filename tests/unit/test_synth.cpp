// Synthetic rooms (afm/synth.h): determinism, furniture dimensions and
// placement, the simulated scan's density and occlusions, and labels that
// expand into positive poses exactly where their furniture is.
#include "afm/afm.h"
#include "afm/synth.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <set>
#include <string>
#include <tuple>
#include <vector>

namespace {

struct RoomDeleter {
    void operator()(afm_synth_room_t *r) const { afm_synth_room_destroy(r); }
};
struct LabelsDeleter {
    void operator()(afm_labels_t *l) const { afm_labels_destroy(l); }
};
struct SceneDeleter {
    void operator()(afm_scene_t *s) const { afm_scene_destroy(s); }
};
using Room = std::unique_ptr<afm_synth_room_t, RoomDeleter>;
using Labels = std::unique_ptr<afm_labels_t, LabelsDeleter>;
using Scene = std::unique_ptr<afm_scene_t, SceneDeleter>;

// A room; cheap = a coarse scan for tests that look at the layout only.
Room make_room(afm_room_kind_t kind, uint64_t seed, bool cheap = false, double side = 0) {
    afm_synth_params_t p;
    afm_synth_params_default(&p);
    p.kind = kind;
    p.seed = seed;
    if (side > 0)
        p.room_min = p.room_max = side;
    if (cheap) {
        p.image_width = 16;
        p.image_height = 12;
        p.views_per_stop = 1;
    }
    afm_synth_room_t *r = afm_synth_room_create(&p);
    EXPECT_NE(r, nullptr) << afm_error_detail();
    return Room(r);
}

std::vector<afm_synth_item_t> items_of(const afm_synth_room_t *r) {
    afm_synth_info_t info;
    afm_synth_room_info(r, &info);
    std::vector<afm_synth_item_t> v(info.n_items);
    for (size_t i = 0; i < v.size(); ++i)
        EXPECT_EQ(afm_synth_room_item(r, i, &v[i]), AFM_OK);
    return v;
}

std::vector<afm_synth_prim_t> prims_of(const afm_synth_room_t *r) {
    afm_synth_info_t info;
    afm_synth_room_info(r, &info);
    std::vector<afm_synth_prim_t> v(info.n_prims);
    for (size_t i = 0; i < v.size(); ++i)
        EXPECT_EQ(afm_synth_room_prim(r, i, &v[i]), AFM_OK);
    return v;
}

// Point-in-primitive, shrunk by `shrink` metres on every side.
bool inside(const afm_synth_prim_t &p, const double q[3], double shrink) {
    const double dz = q[2] - p.center[2];
    if (std::fabs(dz) > p.size[2] / 2 - shrink)
        return false;
    const double dx = q[0] - p.center[0], dy = q[1] - p.center[1];
    if (p.type == AFM_PRIM_CYLINDER)
        return std::hypot(dx, dy) < p.size[0] - shrink;
    const double c = std::cos(p.yaw), s = std::sin(p.yaw);
    return std::fabs(c * dx + s * dy) < p.size[0] / 2 - shrink && std::fabs(-s * dx + c * dy) < p.size[1] / 2 - shrink;
}

// Local coordinates of world (x, y) in an item's frame.
void to_local(const afm_synth_item_t &it, double x, double y, double &lx, double &ly) {
    const double c = std::cos(it.yaw), s = std::sin(it.yaw), dx = x - it.cx, dy = y - it.cy;
    lx = c * dx + s * dy;
    ly = -s * dx + c * dy;
}

bool in_footprint(const afm_synth_item_t &it, double x, double y, double inset) {
    double lx, ly;
    to_local(it, x, y, lx, ly);
    return std::fabs(lx) < it.length / 2 - inset && std::fabs(ly) < it.width / 2 - inset;
}

const afm_room_kind_t kKinds[4] = {AFM_ROOM_OFFICE, AFM_ROOM_LIVING, AFM_ROOM_WORKSHOP, AFM_ROOM_KITCHEN};

} // namespace

TEST(SynthParams, DefaultsAndChecks) {
    afm_synth_params_t p;
    afm_synth_params_default(&p);
    EXPECT_EQ(p.kind, AFM_ROOM_OFFICE);
    EXPECT_DOUBLE_EQ(p.voxel, 0.02);
    p.room_min = 2.0; // below 3 m
    EXPECT_EQ(afm_synth_room_create(&p), nullptr);
    EXPECT_NE(std::string(afm_error_detail()).find("room_min"), std::string::npos);
    afm_synth_params_default(&p);
    p.kind = 9;
    EXPECT_EQ(afm_synth_room_create(&p), nullptr);
    afm_room_kind_t k;
    EXPECT_EQ(afm_room_kind_from_name("workshop", &k), AFM_OK);
    EXPECT_EQ(k, AFM_ROOM_WORKSHOP);
    EXPECT_EQ(afm_room_kind_from_name("garage", &k), AFM_ENOTFOUND);
    EXPECT_STREQ(afm_room_kind_name(AFM_ROOM_KITCHEN), "kitchen");
    EXPECT_EQ(afm_room_kind_name(7), nullptr);
    EXPECT_STREQ(afm_synth_item_kind_name(AFM_ITEM_OFFICE_CHAIR), "office chair");
    afm_synth_room_destroy(nullptr);
}

TEST(SynthRoom, SameSeedSameCloudOtherSeedOther) {
    Room a = make_room(AFM_ROOM_OFFICE, 5, false, 4.0), b = make_room(AFM_ROOM_OFFICE, 5, false, 4.0);
    Room c = make_room(AFM_ROOM_OFFICE, 6, false, 4.0);
    const afm_cloud_t *ca = afm_synth_room_cloud(a.get()), *cb = afm_synth_room_cloud(b.get()),
                      *cc = afm_synth_room_cloud(c.get());
    ASSERT_EQ(afm_cloud_size(ca), afm_cloud_size(cb));
    EXPECT_EQ(std::memcmp(afm_cloud_points(ca), afm_cloud_points(cb), 12 * afm_cloud_size(ca)), 0);
    EXPECT_TRUE(afm_cloud_size(ca) != afm_cloud_size(cc) ||
                std::memcmp(afm_cloud_points(ca), afm_cloud_points(cc), 12 * afm_cloud_size(ca)) != 0);
}

// max_points: exactly that many of the full cloud's points, in its order,
// the same ones every time, spread over the room (not its first rows), and
// the labels untouched.
TEST(SynthScan, MaxPointsKeepsARandomSubsetAndTheLabels) {
    afm_synth_params_t p;
    afm_synth_params_default(&p);
    p.seed = 4;
    p.room_min = p.room_max = 4.0;
    Room full(afm_synth_room_create(&p));
    ASSERT_NE(full, nullptr) << afm_error_detail();
    const afm_cloud_t *cf = afm_synth_room_cloud(full.get());
    const size_t n = afm_cloud_size(cf);
    p.max_points = n / 4;
    Room sparse(afm_synth_room_create(&p)), again(afm_synth_room_create(&p));
    ASSERT_NE(sparse, nullptr) << afm_error_detail();
    const afm_cloud_t *cs = afm_synth_room_cloud(sparse.get());
    ASSERT_EQ(afm_cloud_size(cs), n / 4);
    EXPECT_EQ(std::memcmp(afm_cloud_points(cs), afm_cloud_points(afm_synth_room_cloud(again.get())), 12 * (n / 4)), 0);
    // A subsequence of the full cloud.
    const float *f = afm_cloud_points(cf), *s = afm_cloud_points(cs);
    size_t j = 0;
    for (size_t i = 0; i < n && j < n / 4; ++i)
        if (std::memcmp(f + 3 * i, s + 3 * j, 12) == 0)
            ++j;
    EXPECT_EQ(j, n / 4);
    // Spread: each half of the full cloud's order gives 40-60 % of the kept.
    size_t first_half = 0;
    j = 0;
    for (size_t i = 0; i < n && j < n / 4; ++i)
        if (std::memcmp(f + 3 * i, s + 3 * j, 12) == 0) {
            first_half += i < n / 2;
            ++j;
        }
    EXPECT_GT(first_half, n / 4 * 4 / 10);
    EXPECT_LT(first_half, n / 4 * 6 / 10);
    Labels la(afm_labels_create()), lb(afm_labels_create());
    ASSERT_EQ(afm_synth_room_labels(full.get(), la.get()), AFM_OK);
    ASSERT_EQ(afm_synth_room_labels(sparse.get(), lb.get()), AFM_OK);
    ASSERT_EQ(afm_labels_region_count(la.get()), afm_labels_region_count(lb.get()));
    for (size_t i = 0; i < afm_labels_region_count(la.get()); ++i) {
        afm_region_label_t a, b;
        afm_labels_region(la.get(), i, &a);
        afm_labels_region(lb.get(), i, &b);
        EXPECT_EQ(std::memcmp(&a, &b, sizeof a), 0) << i;
    }
    // More points than the cloud has: every point; out of range: refused.
    p.max_points = n + 1;
    Room all(afm_synth_room_create(&p));
    EXPECT_EQ(afm_cloud_size(afm_synth_room_cloud(all.get())), n);
    p.max_points = 200000000;
    EXPECT_EQ(afm_synth_room_create(&p), nullptr);
    EXPECT_NE(std::string(afm_error_detail()).find("max_points"), std::string::npos);
}

// real_heights: seats and work tops spread as on the real rooms, and over
// most of that spread across a few rooms (not the standard furniture's).
TEST(SynthRoom, RealHeightsSpreadSeatsAndTops) {
    double seat_lo = 9, seat_hi = 0, top_lo = 9, top_hi = 0;
    for (uint64_t seed = 0; seed < 4; ++seed)
        for (afm_room_kind_t kind : {AFM_ROOM_OFFICE, AFM_ROOM_KITCHEN}) {
            afm_synth_params_t p;
            afm_synth_params_default(&p);
            p.kind = kind;
            p.seed = seed;
            p.real_heights = 1;
            p.image_width = 16; // the layout is what is tested
            p.image_height = 12;
            p.views_per_stop = 1;
            Room r(afm_synth_room_create(&p));
            ASSERT_NE(r, nullptr) << afm_error_detail();
            for (const auto &it : items_of(r.get())) {
                if (it.kind == AFM_ITEM_CHAIR || it.kind == AFM_ITEM_OFFICE_CHAIR) {
                    EXPECT_GE(it.surface_z, 0.36 - 1e-9) << it.name;
                    EXPECT_LE(it.surface_z, 0.52 + 1e-9) << it.name;
                    seat_lo = std::min(seat_lo, it.surface_z), seat_hi = std::max(seat_hi, it.surface_z);
                } else if (it.kind == AFM_ITEM_DESK || it.kind == AFM_ITEM_MEETING_TABLE || it.kind == AFM_ITEM_TABLE) {
                    EXPECT_GE(it.surface_z, 0.62 - 1e-9) << it.name;
                    EXPECT_LE(it.surface_z, 0.84 + 1e-9) << it.name;
                    top_lo = std::min(top_lo, it.surface_z), top_hi = std::max(top_hi, it.surface_z);
                }
            }
        }
    EXPECT_LT(seat_lo, 0.41);
    EXPECT_GT(seat_hi, 0.48);
    EXPECT_LT(top_lo, 0.69);
    EXPECT_GT(top_hi, 0.77);
    afm_synth_params_t p;
    afm_synth_params_default(&p);
    EXPECT_EQ(p.real_heights, 0);
    p.real_heights = 2;
    EXPECT_EQ(afm_synth_room_create(&p), nullptr);
}

TEST(SynthRoom, DimensionsInRanges) {
    for (afm_room_kind_t kind : kKinds)
        for (uint64_t seed = 0; seed < 6; ++seed) {
            Room r = make_room(kind, seed, true);
            afm_synth_info_t info;
            ASSERT_EQ(afm_synth_room_info(r.get(), &info), AFM_OK);
            EXPECT_GE(info.size_x, 4.0);
            EXPECT_LE(info.size_y, 8.0);
            EXPECT_GE(info.wall_height, 2.4);
            EXPECT_LE(info.wall_height, 3.0);
            EXPECT_GE(info.n_doors, 1);
            int seats = 0;
            for (const auto &it : items_of(r.get())) {
                const double z = it.surface_z;
                SCOPED_TRACE(std::string(afm_room_kind_name(kind)) + " " + std::to_string(seed) + ": " + it.name);
                switch (it.kind) {
                case AFM_ITEM_SOFA:
                case AFM_ITEM_ARMCHAIR: EXPECT_TRUE(z >= 0.40 && z <= 0.46) << z; ++seats; break;
                case AFM_ITEM_OFFICE_CHAIR: EXPECT_TRUE(z >= 0.42 && z <= 0.47) << z; ++seats; break;
                case AFM_ITEM_CHAIR: EXPECT_TRUE(z >= 0.43 && z <= 0.47) << z; ++seats; break;
                case AFM_ITEM_STOOL: EXPECT_TRUE(z >= 0.60 && z <= 0.72) << z; break;
                case AFM_ITEM_DESK: EXPECT_TRUE(z >= 0.70 && z <= 0.76) << z; break;
                case AFM_ITEM_COUNTER:
                case AFM_ITEM_WORKBENCH: EXPECT_TRUE(z >= 0.85 && z <= 0.95) << z; ++seats; break;
                case AFM_ITEM_COFFEE_TABLE: EXPECT_TRUE(z >= 0.38 && z <= 0.45) << z; break;
                case AFM_ITEM_MEETING_TABLE:
                case AFM_ITEM_TABLE: EXPECT_TRUE(z >= 0.72 && z <= 0.76) << z; break;
                default: break;
                }
                EXPECT_LE(it.z1, info.wall_height);
            }
            EXPECT_GT(seats, 0) << "a room with nowhere to sit or work";
        }
}

TEST(SynthRoom, NoInterpenetrationAndDoorsFree) {
    for (afm_room_kind_t kind : kKinds)
        for (uint64_t seed = 0; seed < 4; ++seed) {
            Room r = make_room(kind, seed, true);
            const auto prims = prims_of(r.get());
            afm_synth_info_t info;
            afm_synth_room_info(r.get(), &info);
            // Brute force: a lattice of points inside each primitive must lie
            // inside no primitive of another item (1 mm of touching allowed).
            for (size_t i = 0; i < prims.size(); ++i) {
                const auto &a = prims[i];
                if (a.item < 0)
                    continue;
                for (int u = 0; u < 5; ++u)
                    for (int v = 0; v < 5; ++v)
                        for (int w = 0; w < 5; ++w) {
                            const double fu = (u + 0.5) / 5 - 0.5, fv = (v + 0.5) / 5 - 0.5, fw = (w + 0.5) / 5 - 0.5;
                            double q[3];
                            if (a.type == AFM_PRIM_BOX) {
                                const double c = std::cos(a.yaw), s = std::sin(a.yaw);
                                const double lx = fu * a.size[0], ly = fv * a.size[1];
                                q[0] = a.center[0] + c * lx - s * ly, q[1] = a.center[1] + s * lx + c * ly;
                            } else {
                                q[0] = a.center[0] + fu * a.size[0], q[1] = a.center[1] + fv * a.size[0];
                            }
                            q[2] = a.center[2] + fw * a.size[2];
                            ASSERT_TRUE(q[0] > 0 && q[1] > 0 && q[0] < info.size_x && q[1] < info.size_y);
                            for (size_t j = 0; j < prims.size(); ++j) {
                                if (prims[j].item != a.item && j != i) {
                                    ASSERT_FALSE(inside(prims[j], q, 0.001))
                                        << afm_room_kind_name(kind) << " seed " << seed << ": item " << a.item
                                        << " enters item " << prims[j].item;
                                }
                            }
                        }
            }
            // Doors: the floor 0.5 m inside every doorway is clear of furniture.
            for (int d = 0; d < info.n_doors; ++d) {
                double seg[4];
                ASSERT_EQ(afm_synth_room_door(r.get(), d, seg), AFM_OK);
                double q[3] = {(seg[0] + seg[2]) / 2, (seg[1] + seg[3]) / 2, 0.3};
                q[0] += q[0] < 0.01 ? 0.5 : q[0] > info.size_x - 0.01 ? -0.5 : 0;
                q[1] += q[1] < 0.01 ? 0.5 : q[1] > info.size_y - 0.01 ? -0.5 : 0;
                for (const auto &p : prims) {
                    if (p.item >= 0) {
                        EXPECT_FALSE(inside(p, q, -0.2)) << "door " << d << " blocked by item " << p.item;
                    }
                }
            }
        }
}

TEST(SynthRoom, ChairsPushedToTheirDesks) {
    int pushed = 0, away = 0;
    for (uint64_t seed = 0; seed < 8; ++seed) {
        Room r = make_room(AFM_ROOM_OFFICE, seed, true);
        const auto items = items_of(r.get());
        for (const auto &c : items) {
            if (c.kind != AFM_ITEM_OFFICE_CHAIR)
                continue;
            if (c.faces_item < 0) {
                ++away;
                continue;
            }
            ++pushed;
            const auto &desk = items[static_cast<size_t>(c.faces_item)];
            // The chair faces the desk ...
            double lx, ly;
            to_local(desk, c.cx, c.cy, lx, ly);
            const double to_desk = std::atan2(desk.cy - c.cy, desk.cx - c.cx);
            EXPECT_LT(std::fabs(std::remainder(c.yaw - to_desk, 2 * M_PI)), 1.2) << c.name;
            // ... and its seat centre is 0.3–0.45 m from the desk's edge it faces.
            const double edge = std::fabs(lx) > desk.length / 2 ? std::fabs(lx) - desk.length / 2
                                                                 : std::fabs(ly) - desk.width / 2;
            EXPECT_GT(edge, 0.30) << c.name;
            EXPECT_LT(edge, 0.45) << c.name;
        }
    }
    EXPECT_GT(pushed, 5);
    EXPECT_GT(away, 0) << "some chairs should be turned away, as real ones are";
}

namespace {

struct Scan {
    Room room;
    std::vector<float> xyz;
    std::vector<afm_synth_item_t> items;
};

Scan scan(afm_room_kind_t kind, uint64_t seed, bool noise = true) {
    afm_synth_params_t p;
    afm_synth_params_default(&p);
    p.kind = kind;
    p.seed = seed;
    if (!noise)
        p.noise_a = p.noise_b = 0;
    Scan s{Room(afm_synth_room_create(&p)), {}, {}};
    const afm_cloud_t *c = afm_synth_room_cloud(s.room.get());
    s.xyz.assign(afm_cloud_points(c), afm_cloud_points(c) + 3 * afm_cloud_size(c));
    s.items = items_of(s.room.get());
    return s;
}

// Floor points (|z| < 3 cm) per m² over the points (x, y) where pred holds,
// estimated on a 5 cm lattice of sample positions.
template <typename Pred> double floor_density(const Scan &s, Pred pred) {
    afm_synth_info_t info;
    afm_synth_room_info(s.room.get(), &info);
    double area = 0;
    for (double x = 0.025; x < info.size_x; x += 0.05)
        for (double y = 0.025; y < info.size_y; y += 0.05)
            area += pred(x, y) ? 0.0025 : 0;
    size_t n = 0;
    for (size_t i = 0; i < s.xyz.size(); i += 3)
        n += std::fabs(s.xyz[i + 2]) < 0.03 && pred(s.xyz[i], s.xyz[i + 1]);
    return area > 0 ? n / area : -1;
}

} // namespace

TEST(SynthScan, DensityLikeAReconstruction) {
    Scan s = scan(AFM_ROOM_OFFICE, 2);
    // One point per 2 cm voxel at most.
    std::set<std::tuple<long, long, long>> voxels;
    for (size_t i = 0; i < s.xyz.size(); i += 3)
        voxels.insert(std::make_tuple(std::lround(std::floor((s.xyz[i] + 4.0) / 0.02)),
                                      std::lround(std::floor((s.xyz[i + 1] + 4.0) / 0.02)),
                                      std::lround(std::floor((s.xyz[i + 2] + 4.01) / 0.02))));
    EXPECT_EQ(voxels.size(), s.xyz.size() / 3);
    // Open floor near the walked path: close to one point per 2 cm square.
    size_t n_path = 0;
    const double *path = afm_synth_room_camera_path(s.room.get(), &n_path);
    ASSERT_GT(n_path, 3u);
    const double d = floor_density(s, [&](double x, double y) {
        for (const auto &it : s.items)
            if (in_footprint(it, x, y, -0.3))
                return false;
        return std::hypot(x - path[0], y - path[1]) < 1.5;
    });
    EXPECT_GT(d, 1500);
    EXPECT_LT(d, 4000);
    for (float z : s.xyz)
        ASSERT_TRUE(std::isfinite(z));
}

TEST(SynthScan, ASingleViewIsOneFrameSeenFromItsCamera) {
    afm_synth_params_t p;
    afm_synth_params_default(&p);
    p.seed = 11;
    Room full(afm_synth_room_create(&p));
    ASSERT_TRUE(full) << afm_error_detail();
    p.single_view = 7;
    Room view(afm_synth_room_create(&p));
    ASSERT_TRUE(view) << afm_error_detail();
    afm_synth_info_t fi, vi;
    afm_synth_room_info(full.get(), &fi);
    afm_synth_room_info(view.get(), &vi);
    EXPECT_EQ(vi.n_viewpoints, 1u);
    EXPECT_GT(vi.n_points, 1000u);
    EXPECT_LT(vi.n_points, fi.n_points / 4);
    // The same room: the walk's draws do not depend on which frame is kept.
    EXPECT_EQ(vi.size_x, fi.size_x);
    EXPECT_EQ(vi.n_items, fi.n_items);
    // The camera is the cloud's sensor origin, on the walk's 2nd stop (6
    // frames a stop), and the camera transform takes it to 0 and every point
    // in front of it (z > 0), within the field of view and range.
    double eye[3], T[16];
    ASSERT_EQ(afm_cloud_sensor_origin(afm_synth_room_cloud(view.get()), eye), AFM_OK);
    size_t n_stops = 0;
    const double *path = afm_synth_room_camera_path(view.get(), &n_stops);
    ASSERT_GT(n_stops, 1u);
    for (int a = 0; a < 3; ++a)
        EXPECT_EQ(eye[a], path[3 + a]);
    ASSERT_EQ(afm_synth_room_view_camera(view.get(), T), AFM_OK);
    for (int i = 0; i < 3; ++i)
        EXPECT_NEAR(T[4 * i] * eye[0] + T[4 * i + 1] * eye[1] + T[4 * i + 2] * eye[2] + T[4 * i + 3], 0, 1e-9);
    const afm_cloud_t *c = afm_synth_room_cloud(view.get());
    const float *xyz = afm_cloud_points(c);
    for (size_t k = 0; k < afm_cloud_size(c); ++k) {
        double q[3];
        for (int i = 0; i < 3; ++i)
            q[i] = T[4 * i] * xyz[3 * k] + T[4 * i + 1] * xyz[3 * k + 1] + T[4 * i + 2] * xyz[3 * k + 2] + T[4 * i + 3];
        ASSERT_GT(q[2], 0.4) << k; // range_min 0.5, less noise
        ASSERT_LE(std::fabs(q[0] / q[2]), std::tan(p.fov_h / 2) + 0.02) << k;
        ASSERT_LE(std::hypot(q[0], q[1], q[2]), p.range_max * 1.3 + 0.1) << k;
    }
    // Not a single view, or a frame past the walk.
    EXPECT_EQ(afm_synth_room_view_camera(full.get(), T), AFM_EINVAL);
    p.single_view = 100000;
    EXPECT_EQ(afm_synth_room_create(&p), nullptr);
    EXPECT_NE(std::string(afm_error_detail()).find("single_view 100000"), std::string::npos) << afm_error_detail();
}

TEST(SynthScan, OccludedSurfacesMissing) {
    int under_sofas = 0, under_tables = 0, behind = 0;
    for (afm_room_kind_t kind : {AFM_ROOM_OFFICE, AFM_ROOM_LIVING}) {
        Scan s = scan(kind, 3, false); // noise-free: what is seen, not how well
        const double open = floor_density(s, [&](double x, double y) {
            for (const auto &it : s.items)
                if (in_footprint(it, x, y, -0.3))
                    return false;
            return true;
        });
        for (const auto &it : s.items) {
            SCOPED_TRACE(it.name);
            if (it.kind == AFM_ITEM_SOFA || it.kind == AFM_ITEM_ARMCHAIR) {
                // Under a sofa (7 cm of gap) the floor is all but missing.
                const double under = floor_density(s, [&](double x, double y) { return in_footprint(it, x, y, 0.12); });
                EXPECT_LT(under, 0.1 * open) << "open floor " << open;
                ++under_sofas;
            }
            if (it.kind == AFM_ITEM_DESK || it.kind == AFM_ITEM_MEETING_TABLE || it.kind == AFM_ITEM_COFFEE_TABLE) {
                // Nothing between the top and 15 cm below it, inside the top
                // (legs stand at the edges): the underside is never seen.
                size_t n = 0;
                for (size_t i = 0; i < s.xyz.size(); i += 3)
                    n += in_footprint(it, s.xyz[i], s.xyz[i + 1], 0.10) && s.xyz[i + 2] < it.surface_z - 0.045 &&
                         s.xyz[i + 2] > it.surface_z - 0.15;
                EXPECT_LT(n, 10u);
                ++under_tables;
            }
            if (it.kind == AFM_ITEM_SHELF || it.kind == AFM_ITEM_CABINET || it.kind == AFM_ITEM_TV_UNIT) {
                // The wall behind a piece standing against it is not seen.
                size_t n = 0;
                for (size_t i = 0; i < s.xyz.size(); i += 3) {
                    double lx, ly;
                    to_local(it, s.xyz[i], s.xyz[i + 1], lx, ly);
                    n += lx < -it.length / 2 - 0.005 && lx > -it.length / 2 - 0.08 && std::fabs(ly) < it.width / 2 - 0.08 &&
                         s.xyz[i + 2] > 0.1 &&
                         s.xyz[i + 2] < (it.kind == AFM_ITEM_TV_UNIT ? it.surface_z : it.z1) - 0.1;
                }
                EXPECT_LT(n, 10u);
                ++behind;
            }
        }
    }
    EXPECT_GT(under_sofas, 0);
    EXPECT_GT(under_tables, 0);
    EXPECT_GT(behind, 0);
}

TEST(SynthScan, MonitorScreensIncomplete) {
    Scan s = scan(AFM_ROOM_OFFICE, 1, false); // noise-free: one layer of points per surface
    const auto prims = prims_of(s.room.get());
    int screens = 0;
    for (const auto &p : prims) {
        if (!p.glossy)
            continue;
        ++screens;
        // Points on the screen's front face vs the points a fully seen face
        // of that size would hold at 2 cm.
        size_t n = 0;
        const double c = std::cos(p.yaw), sn = std::sin(p.yaw);
        for (size_t i = 0; i < s.xyz.size(); i += 3) {
            const double dx = s.xyz[i] - p.center[0], dy = s.xyz[i + 1] - p.center[1], dz = s.xyz[i + 2] - p.center[2];
            const double lx = c * dx + sn * dy, ly = -sn * dx + c * dy;
            // 2 cm in from the edges: the monitor's frame shows around them.
            n += std::fabs(lx - p.size[0] / 2) < 0.01 && std::fabs(ly) < p.size[1] / 2 - 0.02 &&
                 std::fabs(dz) < p.size[2] / 2 - 0.02;
        }
        const double full = (p.size[1] - 0.04) * (p.size[2] - 0.04) / (0.02 * 0.02);
        EXPECT_LT(n, 0.4 * full) << "screen of item " << p.item;
    }
    EXPECT_GT(screens, 0);
}

namespace {


// Positives of one label alone.
size_t expand_one(const afm_region_label_t &l, const afm_scene_t *scene, std::vector<afm_pose_t> *out = nullptr) {
    afm_skeleton_t sk;
    EXPECT_EQ(afm_skeleton_builtin_by_name(l.affordance, &sk), AFM_OK);
    Labels one(afm_labels_create());
    EXPECT_EQ(afm_labels_add_region(one.get(), &l), AFM_OK);
    EXPECT_EQ(afm_labels_expand(one.get(), scene, &sk, 1, nullptr), AFM_OK);
    const afm_pose_t *poses = nullptr;
    size_t n = 0;
    afm_labels_poses(one.get(), l.affordance, &poses, &n);
    if (out)
        out->assign(poses, poses + n);
    return n;
}

} // namespace

TEST(SynthLabels, EverySeatAndCounterYieldsPositivesWhereItIs) {
    for (afm_room_kind_t kind : kKinds) {
        Room r = make_room(kind, 4);
        Scene scene(afm_scene_create(afm_synth_room_cloud(r.get()), nullptr));
        ASSERT_NE(scene, nullptr) << afm_error_detail();
        Labels labels(afm_labels_create());
        ASSERT_EQ(afm_synth_room_labels(r.get(), labels.get()), AFM_OK);
        ASSERT_GT(afm_labels_region_count(labels.get()), 0u);
        const auto items = items_of(r.get());
        for (size_t i = 0; i < afm_labels_region_count(labels.get()); ++i) {
            afm_region_label_t l;
            ASSERT_EQ(afm_labels_region(labels.get(), i, &l), AFM_OK);
            SCOPED_TRACE(std::string(afm_room_kind_name(kind)) + ": " + l.affordance + " at " + l.source);
            const afm_synth_item_t *src = nullptr;
            for (const auto &it : items)
                if (std::strcmp(it.name, l.source) == 0)
                    src = &it;
            ASSERT_NE(src, nullptr);
            std::vector<afm_pose_t> poses;
            EXPECT_GT(expand_one(l, scene.get(), &poses), 0u);
            afm_skeleton_t sk;
            afm_skeleton_builtin_by_name(l.affordance, &sk);
            for (const auto &p : poses) {
                float J[AFM_JOINT_COUNT][3];
                afm_skeleton_place(&sk, &p, J);
                const bool standing = std::strcmp(l.affordance, "standing-working") == 0;
                for (int j : {AFM_JOINT_LEFT_HIP, AFM_JOINT_RIGHT_HIP}) {
                    if (standing) {
                        // In front of the counter, within half a metre of it.
                        double lx, ly;
                        to_local(*src, J[j][0], J[j][1], lx, ly);
                        EXPECT_GT(lx, src->length / 2);
                        EXPECT_LT(lx, src->length / 2 + 0.5);
                    } else {
                        EXPECT_TRUE(in_footprint(*src, J[j][0], J[j][1], 0)) << "hip off the seat";
                    }
                }
                if (!standing) {
                    EXPECT_TRUE(in_footprint(*src, p.x, p.y, -0.25)) << "torso far from the seat";
                }
            }
        }
    }
}

TEST(SynthLabels, ChairTurnedAwayCannotSitAndWork) {
    int tested = 0;
    for (uint64_t seed = 0; seed < 12 && tested < 2; ++seed) {
        Room r = make_room(AFM_ROOM_OFFICE, seed);
        const auto items = items_of(r.get());
        Scene scene;
        for (const auto &c : items) {
            if (c.kind != AFM_ITEM_OFFICE_CHAIR || c.faces_item >= 0)
                continue;
            // The desk or table it was turned away from: the nearest one.
            const afm_synth_item_t *desk = nullptr;
            for (const auto &d : items)
                if ((d.kind == AFM_ITEM_DESK || d.kind == AFM_ITEM_MEETING_TABLE) &&
                    (!desk || std::hypot(d.cx - c.cx, d.cy - c.cy) < std::hypot(desk->cx - c.cx, desk->cy - c.cy)))
                    desk = &d;
            ASSERT_NE(desk, nullptr);
            if (!scene)
                scene.reset(afm_scene_create(afm_synth_room_cloud(r.get()), nullptr));
            // What the generator would have labelled had the chair faced the
            // desk: the same regions with the desk's top as work surface.
            Labels labels(afm_labels_create());
            ASSERT_EQ(afm_synth_room_labels(r.get(), labels.get()), AFM_OK);
            for (size_t i = 0; i < afm_labels_region_count(labels.get()); ++i) {
                afm_region_label_t l;
                afm_labels_region(labels.get(), i, &l);
                if (std::strcmp(l.source, c.name) != 0)
                    continue;
                EXPECT_STREQ(l.affordance, "sitting-relaxing");
                std::snprintf(l.affordance, sizeof l.affordance, "sitting-working");
                l.has_work_surface = 1;
                l.work_surface = afm_region_t{desk->cx, desk->cy, desk->length, desk->width, desk->yaw,
                                              desk->surface_z - 0.05, desk->surface_z + 0.30};
                EXPECT_EQ(expand_one(l, scene.get()), 0u) << c.name << " turned away from " << desk->name;
                ++tested;
            }
        }
    }
    EXPECT_GT(tested, 0);
}

// swivel: office chairs at desks turned 25-80 degrees on their base, their
// sitting-working labels still facing the desk (the feet region's yaw), and
// the poses those labels accept face the desk too.
TEST(SynthLabels, SwivelledChairsStillSitAndWorkFacingTheDesk) {
    int swivelled = 0, with_poses = 0;
    for (uint64_t seed = 0; seed < 4; ++seed) {
        afm_synth_params_t p;
        afm_synth_params_default(&p);
        p.seed = seed;
        p.swivel = 1;
        Room r(afm_synth_room_create(&p));
        ASSERT_NE(r, nullptr) << afm_error_detail();
        Scene scene(afm_scene_create(afm_synth_room_cloud(r.get()), nullptr));
        Labels labels(afm_labels_create());
        ASSERT_EQ(afm_synth_room_labels(r.get(), labels.get()), AFM_OK);
        const auto items = items_of(r.get());
        for (size_t i = 0; i < afm_labels_region_count(labels.get()); ++i) {
            afm_region_label_t l;
            afm_labels_region(labels.get(), i, &l);
            const afm_synth_item_t *chair = nullptr;
            for (const auto &it : items)
                if (std::strcmp(it.name, l.source) == 0)
                    chair = &it;
            ASSERT_NE(chair, nullptr);
            if (chair->kind != AFM_ITEM_OFFICE_CHAIR || chair->faces_item < 0)
                continue;
            const double turn = std::remainder(chair->yaw - l.feet.yaw, 2 * M_PI);
            if (std::fabs(turn) < 0.3)
                continue; // square to its desk
            SCOPED_TRACE(l.source);
            ++swivelled;
            EXPECT_GE(std::fabs(turn), 0.45 - 1e-9);
            EXPECT_LE(std::fabs(turn), 1.40 + 1e-9);
            EXPECT_STREQ(l.affordance, "sitting-working");
            EXPECT_EQ(l.has_work_surface, 1);
            std::vector<afm_pose_t> poses;
            if (expand_one(l, scene.get(), &poses) > 0)
                ++with_poses;
            for (const afm_pose_t &q : poses)
                EXPECT_LT(std::fabs(std::remainder(q.theta - l.feet.yaw, 2 * M_PI)), 0.8) << q.theta;
        }
    }
    EXPECT_GE(swivelled, 4);
    EXPECT_GE(with_poses, swivelled / 2); // most can be sat at
}

TEST(SynthRender, PlanViewPng) {
    Room r = make_room(AFM_ROOM_LIVING, 1, true);
    Labels labels(afm_labels_create());
    ASSERT_EQ(afm_synth_room_labels(r.get(), labels.get()), AFM_OK);
    const std::string path = ::testing::TempDir() + "afm_synth_plan.png";
    ASSERT_EQ(afm_synth_render_png(r.get(), labels.get(), 40, path.c_str()), AFM_OK) << afm_error_detail();
    FILE *f = std::fopen(path.c_str(), "rb");
    ASSERT_NE(f, nullptr);
    unsigned char sig[8] = {0};
    EXPECT_EQ(std::fread(sig, 1, 8, f), 8u);
    std::fclose(f);
    EXPECT_EQ(sig[1], 'P');
    std::remove(path.c_str());
    EXPECT_EQ(afm_synth_render_png(r.get(), nullptr, 5, path.c_str()), AFM_EINVAL);
}

// chair_gap: a chair pushed to a desk stands with its seat's front that far
// from the edge, so its centre is the gap plus half the seat's depth
// (0.40-0.48 m) from the desk's rectangle; out-of-range gaps are refused.
TEST(SynthLayout, ChairGapSetsHowFarChairsStandFromTheirDesk) {
    const auto edge_distance = [](const afm_synth_item_t &c, const afm_synth_item_t &d) {
        const double dx = c.cx - d.cx, dy = c.cy - d.cy, ca = std::cos(d.yaw), sa = std::sin(d.yaw);
        const double u = std::fabs(ca * dx + sa * dy) - d.length / 2, v = std::fabs(-sa * dx + ca * dy) - d.width / 2;
        return std::hypot(std::max(u, 0.0), std::max(v, 0.0));
    };
    for (double gap : {0.10, 0.35}) {
        int chairs = 0;
        for (uint64_t seed = 0; seed < 6; ++seed) {
            afm_synth_params_t p;
            afm_synth_params_default(&p);
            p.seed = seed;
            p.chair_gap_min = p.chair_gap_max = gap;
            p.views_per_stop = 1; // the layout is the test, not the scan
            p.view_spacing = 5;
            Room r(afm_synth_room_create(&p));
            ASSERT_NE(r, nullptr) << afm_error_detail();
            const auto items = items_of(r.get());
            for (const auto &c : items) {
                if ((c.kind != AFM_ITEM_OFFICE_CHAIR && c.kind != AFM_ITEM_CHAIR) || c.faces_item < 0)
                    continue;
                const double d = edge_distance(c, items[static_cast<size_t>(c.faces_item)]);
                EXPECT_GE(d, gap + 0.20 - 0.01) << c.name;
                EXPECT_LE(d, gap + 0.24 + 0.01) << c.name;
                ++chairs;
            }
        }
        EXPECT_GE(chairs, 4) << gap;
    }
    afm_synth_params_t p;
    afm_synth_params_default(&p);
    EXPECT_DOUBLE_EQ(p.chair_gap_min, 0.10);
    EXPECT_DOUBLE_EQ(p.chair_gap_max, 0.18);
    p.chair_gap_min = 0.3;
    p.chair_gap_max = 0.2;
    EXPECT_EQ(afm_synth_room_create(&p), nullptr);
    EXPECT_NE(std::strstr(afm_error_detail(), "chair_gap_max"), nullptr) << afm_error_detail();
    p.chair_gap_min = 0;
    p.chair_gap_max = 0.7;
    EXPECT_EQ(afm_synth_room_create(&p), nullptr);
}
