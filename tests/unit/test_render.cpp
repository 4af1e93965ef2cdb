// Plan views: they are written as PNGs of the documented size, show what the
// scene holds where it holds it, and refuse bad arguments.
#include "afm/render.h"

#include "scene_fixtures.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include <cstdio>
#include <string>
#include <unistd.h>

namespace {

std::string temp_png(const char *tag) {
    return std::string(testing::TempDir()) + "afm-render-" + tag + "-" + std::to_string(getpid()) + ".png";
}

} // namespace

TEST(Render, EveryViewWritesAPngOfThePlanSize) {
    auto cloud = fixtures::make_cloud(fixtures::small_room());
    auto s = fixtures::make_scene(cloud.get());
    afm_scene_info_t in;
    ASSERT_EQ(afm_scene_info(s.get(), &in), AFM_OK);
    afm_render_params_t p;
    afm_render_params_default(&p);
    p.pixels_per_voxel = 3;
    for (afm_scene_view_t v : {AFM_VIEW_HEIGHT, AFM_VIEW_DISTANCE, AFM_VIEW_NORMALS}) {
        std::string path = temp_png("view");
        ASSERT_EQ(afm_render_scene_png(s.get(), v, &p, path.c_str()), AFM_OK) << afm_error_detail();
        cv::Mat img = cv::imread(path, cv::IMREAD_COLOR);
        ASSERT_FALSE(img.empty()) << path;
        EXPECT_GE(img.cols, in.nx * 3);
        EXPECT_GE(img.rows, in.ny * 3);
        std::remove(path.c_str());
    }
}

TEST(Render, HeightViewColoursTheTableAndLeavesEmptyColumnsWhite) {
    auto cloud = fixtures::make_cloud(fixtures::small_room());
    auto s = fixtures::make_scene(cloud.get());
    afm_scene_info_t in;
    ASSERT_EQ(afm_scene_info(s.get(), &in), AFM_OK);
    afm_render_params_t p;
    afm_render_params_default(&p);
    p.pixels_per_voxel = 4;
    std::string path = temp_png("height");
    ASSERT_EQ(afm_render_scene_png(s.get(), AFM_VIEW_HEIGHT, &p, path.c_str()), AFM_OK);
    cv::Mat img = cv::imread(path, cv::IMREAD_COLOR);
    std::remove(path.c_str());
    ASSERT_FALSE(img.empty());
    // Pixel of a world point: the plan starts 12 px from the left and 28 px
    // from the top (canvas.cpp), +y up.
    auto pixel = [&](double x, double y) {
        int i = static_cast<int>((x - in.origin[0]) / in.resolution), j = static_cast<int>((y - in.origin[1]) / in.resolution);
        return img.at<cv::Vec3b>(28 + (in.ny - 1 - j) * 4 + 2, 12 + i * 4 + 2);
    };
    cv::Vec3b outside = pixel(-0.5, -0.5), table = pixel(2.0, 1.5), floor = pixel(0.6, 0.6);
    EXPECT_EQ(outside, cv::Vec3b(255, 255, 255));
    EXPECT_NE(table, cv::Vec3b(255, 255, 255));
    EXPECT_NE(table, floor); // 0.76 m and 0 m above the floor differ in colour
}

TEST(Render, RefusesBadArguments) {
    auto cloud = fixtures::make_cloud(fixtures::small_room());
    auto s = fixtures::make_scene(cloud.get());
    afm_render_params_t p;
    afm_render_params_default(&p);
    EXPECT_EQ(afm_render_scene_png(nullptr, AFM_VIEW_HEIGHT, &p, "/tmp/x.png"), AFM_EINVAL);
    EXPECT_EQ(afm_render_scene_png(s.get(), 99, &p, "/tmp/x.png"), AFM_EINVAL);
    p.pixels_per_voxel = 0;
    EXPECT_EQ(afm_render_scene_png(s.get(), AFM_VIEW_HEIGHT, &p, "/tmp/x.png"), AFM_EINVAL);
    afm_render_params_default(&p);
    EXPECT_EQ(afm_render_scene_png(s.get(), AFM_VIEW_HEIGHT, &p, "/nonexistent-dir/x.png"), AFM_EIO);
    EXPECT_NE(std::string(afm_error_detail()).find("/nonexistent-dir/x.png"), std::string::npos);
    // Two points 300 m apart at 1 m voxels: 302 voxels × 64 px > 16384 px.
    std::vector<float> far = {0, 0, 0, 300, 0, 0};
    auto wide_cloud = fixtures::make_cloud(far);
    auto wide = fixtures::make_scene(wide_cloud.get(), 1.0, 1.0);
    p.pixels_per_voxel = 64;
    EXPECT_EQ(afm_render_scene_png(wide.get(), AFM_VIEW_HEIGHT, &p, "/tmp/x.png"), AFM_ERANGE);
}
