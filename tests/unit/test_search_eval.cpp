// Judging object search on synthetic rooms (afm/search_eval.h): what a
// camera sees of a monitor from in front, behind, turned away and out of
// range, and the even-coverage baseline.
#include "afm/search_eval.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

namespace {

struct RoomDeleter {
    void operator()(afm_synth_room_t *r) const { afm_synth_room_destroy(r); }
};

TEST(SearchEval, CameraSeesAMonitorFromTheFrontOnly) {
    afm_synth_params_t sp;
    afm_synth_params_default(&sp);
    sp.kind = AFM_ROOM_OFFICE;
    sp.seed = 1;
    std::unique_ptr<afm_synth_room_t, RoomDeleter> room(afm_synth_room_create(&sp));
    ASSERT_TRUE(room) << afm_error_detail();
    afm_synth_info_t info;
    ASSERT_EQ(afm_synth_room_info(room.get(), &info), AFM_OK);
    std::vector<afm_synth_item_t> monitors;
    for (size_t i = 0; i < info.n_items; ++i) {
        afm_synth_item_t it;
        ASSERT_EQ(afm_synth_room_item(room.get(), i, &it), AFM_OK);
        if (it.kind == AFM_ITEM_MONITOR)
            monitors.push_back(it);
    }
    ASSERT_FALSE(monitors.empty());
    const afm_synth_item_t &m = monitors[0];
    const double fx = std::cos(m.yaw), fy = std::sin(m.yaw);
    // 1.5 m in front of it, looking back at it; the same turned away; from
    // behind it (through its back); and 6 m away, beyond the depth range.
    const afm_viewpoint_t views[4] = {
        {m.cx + 1.5 * fx, m.cy + 1.5 * fy, std::atan2(-fy, -fx), 0},
        {m.cx + 1.5 * fx, m.cy + 1.5 * fy, std::atan2(fy, fx), 0},
        {m.cx - 1.0 * fx, m.cy - 1.0 * fy, std::atan2(fy, fx), 0},
        {m.cx + 6.0 * fx, m.cy + 6.0 * fy, std::atan2(-fy, -fx), 0},
    };
    afm_search_eval_t e;
    std::vector<unsigned char> seen(4 * monitors.size(), 7);
    ASSERT_EQ(afm_search_eval_synth(room.get(), AFM_ITEM_MONITOR, views, 4, nullptr, &e, seen.data()), AFM_OK)
        << afm_error_detail();
    EXPECT_EQ(e.n_objects, monitors.size());
    EXPECT_EQ(e.n_views, 4u);
    EXPECT_EQ(seen[0 * monitors.size()], 1) << "from the front";
    EXPECT_EQ(seen[1 * monitors.size()], 0) << "turned away";
    EXPECT_EQ(seen[2 * monitors.size()], 0) << "from behind: the screen faces away";
    EXPECT_EQ(seen[3 * monitors.size()], 0) << "beyond the depth range";
    EXPECT_GE(e.objects_seen, 1u);
    EXPECT_GE(e.views_with_object, 1u);
    for (unsigned char v : seen)
        EXPECT_TRUE(v == 0 || v == 1);

    // With a wide incidence limit the back is still not the face; with a
    // longer range the far view sees it.
    afm_camera_params_t cam;
    afm_camera_params_default(&cam);
    EXPECT_EQ(cam.height, 1.2);
    EXPECT_EQ(cam.range_max, 4.0);
    cam.range_max = 8.0;
    ASSERT_EQ(afm_search_eval_synth(room.get(), AFM_ITEM_MONITOR, views + 3, 1, &cam, &e, seen.data()), AFM_OK);
    EXPECT_EQ(seen[0], 1) << "in range now";

    // Errors.
    EXPECT_EQ(afm_search_eval_synth(nullptr, AFM_ITEM_MONITOR, views, 4, nullptr, &e, nullptr), AFM_EINVAL);
    EXPECT_EQ(afm_search_eval_synth(room.get(), 99, views, 4, nullptr, &e, nullptr), AFM_EINVAL);
    cam.samples = 0;
    EXPECT_EQ(afm_search_eval_synth(room.get(), AFM_ITEM_MONITOR, views, 4, &cam, &e, nullptr), AFM_EINVAL);
    ASSERT_EQ(afm_search_eval_synth(room.get(), AFM_ITEM_MONITOR, nullptr, 0, nullptr, &e, nullptr), AFM_OK);
    EXPECT_EQ(e.objects_seen, 0u);
}

TEST(SearchEval, CoverageIsGreedyAndCoversAnOpenRoom) {
    // A 3 m × 3 m room at 0.1 m: a border of walls, a pillar in the middle.
    const int n = 30;
    std::vector<float> cells(size_t(n) * n, 0.0f);
    for (int i = 0; i < n; ++i) {
        cells[size_t(i)] = cells[size_t(n - 1) * n + size_t(i)] = 1.0f;
        cells[size_t(i) * n] = cells[size_t(i) * n + size_t(n - 1)] = 1.0f;
    }
    for (int y = 13; y < 17; ++y)
        for (int x = 13; x < 17; ++x)
            cells[size_t(y) * n + size_t(x)] = 1.0f;
    afm_grid_t g{n, n, 0.1, 0.0, 0.0, cells.data()};
    std::vector<afm_viewpoint_t> out(40);
    size_t got = 0;
    afm_camera_params_t cam;
    afm_camera_params_default(&cam);
    cam.range_min = 0.0;
    ASSERT_EQ(afm_search_coverage_viewpoints(&g, &g, 40, 0.5, &cam, out.data(), &got), AFM_OK) << afm_error_detail();
    ASSERT_GT(got, 1u);
    ASSERT_LT(got, 40u) << "stops once nothing more can be covered";
    size_t total = 0;
    for (size_t i = 0; i < got; ++i) {
        if (i > 0) {
            EXPECT_LE(out[i].value, out[i - 1].value) << "greedy gains never grow";
        }
        EXPECT_GT(out[i].value, 0);
        total += size_t(out[i].value);
        const int ix = int(out[i].x / 0.1), iy = int(out[i].y / 0.1);
        EXPECT_EQ(cells[size_t(iy) * n + size_t(ix)], 0.0f) << "views stand on free cells";
    }
    // Targets: free cells every 0.2 m (cells 1, 3, …, 29 on each axis).
    size_t targets = 0;
    for (int y = 1; y < n; y += 2)
        for (int x = 1; x < n; x += 2)
            targets += cells[size_t(y) * n + size_t(x)] == 0.0f;
    EXPECT_EQ(total, targets) << "every target seen in the end";

    afm_grid_t other{n, n + 1, 0.1, 0.0, 0.0, cells.data()};
    EXPECT_EQ(afm_search_coverage_viewpoints(&g, &other, 4, 0.5, nullptr, out.data(), &got), AFM_EMISMATCH);
    EXPECT_EQ(afm_search_coverage_viewpoints(&g, &g, 0, 0.5, nullptr, out.data(), &got), AFM_EINVAL);
    EXPECT_EQ(afm_search_coverage_viewpoints(&g, &g, 4, 0.01, nullptr, out.data(), &got), AFM_EINVAL);
}

} // namespace
