// Plan views with overlays (afm_render_plan_png): every overlay lands where
// its map-frame coordinates say, grids of another geometry line up, and bad
// overlays are refused.
#include "afm/plan.h"
#include "afm/render.h"

#include "scene_fixtures.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>
#include <unistd.h>

namespace {

std::string temp_png(const char *tag) {
    return std::string(testing::TempDir()) + "afm-plan-view-" + tag + "-" + std::to_string(getpid()) + ".png";
}

struct Grid {
    afm_grid_t g{};
    ~Grid() { afm_grid_free(&g); }
};

struct Picture {
    cv::Mat img;
    afm_scene_info_t in{};
    int ppv = 4;
    // The pixel at map-frame (x, y): the plan starts 12 px from the left and
    // 28 px from the top (canvas.h, PlanTransform), +y up.
    cv::Vec3b at(double x, double y) const {
        const int px = 12 + static_cast<int>(std::floor((x - in.origin[0]) / in.resolution * ppv));
        const int py = 28 + static_cast<int>(std::floor((in.ny - (y - in.origin[1]) / in.resolution) * ppv));
        return img.at<cv::Vec3b>(py, px);
    }
};

Picture draw(const afm_scene_t *s, const afm_render_overlay_t &o, int ppv = 4) {
    Picture p;
    p.ppv = ppv;
    EXPECT_EQ(afm_scene_info(s, &p.in), AFM_OK);
    afm_render_params_t rp;
    afm_render_params_default(&rp);
    rp.pixels_per_voxel = ppv;
    const std::string path = temp_png("draw");
    EXPECT_EQ(afm_render_plan_png(s, &o, &rp, path.c_str()), AFM_OK) << afm_error_detail();
    p.img = cv::imread(path, cv::IMREAD_COLOR);
    std::remove(path.c_str());
    EXPECT_FALSE(p.img.empty());
    return p;
}

int diff(cv::Vec3b a, cv::Vec3b b) {
    return std::abs(a[0] - b[0]) + std::abs(a[1] - b[1]) + std::abs(a[2] - b[2]);
}

} // namespace

TEST(PlanView, AnEmptyOverlayIsTheTopViewWithALegendStrip) {
    auto cloud = fixtures::make_cloud(fixtures::small_room());
    auto s = fixtures::make_scene(cloud.get());
    afm_render_overlay_t o{};
    const Picture p = draw(s.get(), o);
    EXPECT_GE(p.img.cols, p.in.nx * 4 + 24 + 200); // the plan, its frame, the legend strip
    EXPECT_GE(p.img.rows, p.in.ny * 4 + 28);
    EXPECT_EQ(p.at(-0.55, -0.55), cv::Vec3b(255, 255, 255)); // nothing scanned there
    EXPECT_NE(p.at(2.05, 1.55), p.at(0.65, 0.65));           // the table is darker than the floor
}

TEST(PlanView, LinesMarkersAndGlyphsLandOnTheirMapCoordinates) {
    auto cloud = fixtures::make_cloud(fixtures::small_room());
    auto s = fixtures::make_scene(cloud.get());
    const double xy[4] = {0.5, 0.55, 3.5, 0.55};
    afm_render_line_t line{xy, 2, {0, 150, 255}, 6, "a path"};
    const double start[2] = {0.45, 2.55}, goal[2] = {3.55, 2.55};
    afm_map_skeleton_t sk{};
    sk.x = 1.05f, sk.y = 2.05f, sk.theta = 0, sk.probability = 0.9f;
    afm_viewpoint_t vp{3.05, 1.55, M_PI / 2, 1.0};
    afm_render_overlay_t o{};
    o.title = "test";
    o.lines = &line;
    o.n_lines = 1;
    o.start = start;
    o.goal = goal;
    o.skeletons = &sk;
    o.n_skeletons = 1;
    o.skeleton_affordance = "sitting-working";
    o.viewpoints = &vp;
    o.n_viewpoints = 1;
    const Picture p = draw(s.get(), o);
    EXPECT_LE(diff(p.at(2.0, 0.55), cv::Vec3b(255, 150, 0)), 6) << p.at(2.0, 0.55); // BGR of rgb {0, 150, 255}
    EXPECT_LE(p.at(0.45, 2.55)[0], 60);             // the start marker: a dark dot, ...
    EXPECT_GE(p.at(0.45 + 0.1, 2.55)[0], 200);      // ... a white disc ...
    EXPECT_LE(p.at(0.45 + 0.175, 2.55)[0], 60);     // ... in a dark ring
    EXPECT_LE(p.at(3.55, 2.55)[1], 60);             // the goal: a dark diamond
    EXPECT_LE(diff(p.at(1.05, 2.05), cv::Vec3b(40, 40, 220)), 10); // a filled sitting-working torso (red)
    const cv::Vec3b arrow = p.at(3.05, 1.55 + 0.25); // the viewpoint's heading arrow points up (+y)
    EXPECT_GT(arrow[0], arrow[2] + 100) << arrow;    // blue
}

TEST(PlanView, OnlyLabelledLinesTakeALegendRowAndTheStripFitsItsText) {
    auto cloud = fixtures::make_cloud(fixtures::small_room());
    auto s = fixtures::make_scene(cloud.get());
    afm_render_overlay_t o{};
    const Picture empty = draw(s.get(), o);
    // 500 unlabelled lines (afm-test's predicted cells) and one labelled.
    const double xy[4] = {0.5, 0.55, 3.5, 0.55};
    std::vector<afm_render_line_t> lines(500, afm_render_line_t{xy, 2, {0, 150, 255}, 1, nullptr});
    lines[0].label = "predicted";
    o.lines = lines.data();
    o.n_lines = lines.size();
    const Picture many = draw(s.get(), o);
    EXPECT_EQ(many.img.rows, empty.img.rows);
    EXPECT_EQ(many.img.cols, empty.img.cols);
    // A skeleton legend longer than the default strip widens it.
    afm_map_skeleton_t sk{};
    sk.x = 1.05f, sk.y = 2.05f;
    o.skeletons = &sk;
    o.n_skeletons = 1;
    o.skeleton_affordance = "sitting-working";
    const std::string label(60, 'x');
    o.skeleton_label = label.c_str();
    const Picture wide = draw(s.get(), o);
    EXPECT_GT(wide.img.cols, empty.img.cols + 100);
}

TEST(PlanView, HeatAndBlockedCellsOfAnotherGeometryLineUp) {
    auto cloud = fixtures::make_cloud(fixtures::small_room());
    auto s = fixtures::make_scene(cloud.get());
    // A 0.5 m grid whose cell (2, 1), x in [1, 1.5), y in [0.5, 1), is hot,
    // and a 0.25 m obstacle grid blocking x in [2.5, 3), y in [2, 2.5).
    Grid heat, blocked;
    ASSERT_EQ(afm_grid_create(&heat.g, 8, 6, 0.5, 0.0, 0.0, 0.0f), AFM_OK);
    heat.g.cells[1 * 8 + 2] = 10.0f;
    ASSERT_EQ(afm_grid_create(&blocked.g, 16, 12, 0.25, 0.0, 0.0, 0.0f), AFM_OK);
    for (int iy = 8; iy < 10; ++iy)
        for (int ix = 10; ix < 12; ++ix)
            blocked.g.cells[iy * 16 + ix] = 1.0f;
    afm_render_overlay_t plain{};
    const Picture a = draw(s.get(), plain);
    afm_render_overlay_t o{};
    o.heat = &heat.g;
    o.heat_lo = 0;
    o.heat_hi = 10;
    o.heat_label = "cost";
    o.blocked = &blocked.g;
    o.blocked_label = "blocked";
    const Picture b = draw(s.get(), o);
    // Inside the hot cell: inferno's top (pale yellow) over the floor.
    const cv::Vec3b hot = b.at(1.25, 0.75);
    EXPECT_GT(hot[2], 200) << hot;
    EXPECT_LT(hot[0], hot[2] - 40) << hot;
    // Just outside it, and at zero heat: unchanged.
    EXPECT_EQ(b.at(0.95, 0.75), a.at(0.95, 0.75));
    EXPECT_EQ(b.at(1.55, 0.75), a.at(1.55, 0.75));
    EXPECT_EQ(b.at(1.25, 1.05), a.at(1.25, 1.05));
    // Blocked cells are darker; their neighbours are not.
    const cv::Vec3b shaded = b.at(2.75, 2.25), before = a.at(2.75, 2.25);
    EXPECT_LT(shaded[1], before[1]);
    EXPECT_NEAR(shaded[1], before[1] * 0.8, 1.5);
    EXPECT_EQ(b.at(3.05, 2.25), a.at(3.05, 2.25));
    EXPECT_EQ(b.at(2.75, 2.55), a.at(2.75, 2.55));
}

TEST(PlanView, RefusesBadArguments) {
    auto cloud = fixtures::make_cloud(fixtures::small_room());
    auto s = fixtures::make_scene(cloud.get());
    const std::string path = temp_png("bad");
    afm_render_overlay_t o{};
    EXPECT_EQ(afm_render_plan_png(nullptr, &o, nullptr, path.c_str()), AFM_EINVAL);
    EXPECT_EQ(afm_render_plan_png(s.get(), nullptr, nullptr, path.c_str()), AFM_EINVAL);
    EXPECT_EQ(afm_render_plan_png(s.get(), &o, nullptr, nullptr), AFM_EINVAL);
    afm_render_params_t rp;
    afm_render_params_default(&rp);
    rp.pixels_per_voxel = 0;
    EXPECT_EQ(afm_render_plan_png(s.get(), &o, &rp, path.c_str()), AFM_EINVAL);

    Grid heat;
    ASSERT_EQ(afm_grid_create(&heat.g, 4, 4, 0.5, 0, 0, 1.0f), AFM_OK);
    o.heat = &heat.g;
    o.heat_lo = 1, o.heat_hi = 1; // an empty range
    EXPECT_EQ(afm_render_plan_png(s.get(), &o, nullptr, path.c_str()), AFM_EINVAL);
    o.heat_hi = NAN;
    EXPECT_EQ(afm_render_plan_png(s.get(), &o, nullptr, path.c_str()), AFM_EINVAL);
    afm_grid_t broken = heat.g;
    broken.nx = 0;
    o.heat = &broken;
    o.heat_hi = 2;
    EXPECT_EQ(afm_render_plan_png(s.get(), &o, nullptr, path.c_str()), AFM_EINVAL);
    o = afm_render_overlay_t{};

    afm_render_line_t line{nullptr, 3, {0, 0, 0}, 0, nullptr};
    o.lines = &line;
    o.n_lines = 1;
    EXPECT_EQ(afm_render_plan_png(s.get(), &o, nullptr, path.c_str()), AFM_EINVAL);
    const double nan_xy[2] = {NAN, 1};
    line.xy = nan_xy;
    line.n = 1;
    EXPECT_EQ(afm_render_plan_png(s.get(), &o, nullptr, path.c_str()), AFM_EINVAL);
    EXPECT_NE(std::string(afm_error_detail()).find("line 0"), std::string::npos) << afm_error_detail();
    o = afm_render_overlay_t{};
    o.n_viewpoints = 2; // and no array
    EXPECT_EQ(afm_render_plan_png(s.get(), &o, nullptr, path.c_str()), AFM_EINVAL);
    o = afm_render_overlay_t{};
    o.start = nan_xy;
    EXPECT_EQ(afm_render_plan_png(s.get(), &o, nullptr, path.c_str()), AFM_EINVAL);

    o = afm_render_overlay_t{};
    EXPECT_EQ(afm_render_plan_png(s.get(), &o, nullptr, "/nonexistent-dir/x.png"), AFM_EIO);
    EXPECT_NE(std::string(afm_error_detail()).find("/nonexistent-dir/x.png"), std::string::npos);
}
