// afm-scene: load a scan, build afm's voxel scene, say what was found and,
// with --out, draw it. The first thing to run on a new scan: it shows whether
// the floor, the normals and the extent came out as they should before any
// learning or mapping is trusted.
#include "afm/afm.h"
#include "afm/render.h"

#include "../common/level_option.h"
#include "../common/cli.h"

#include <cerrno>
#include <getopt.h>
#include <strings.h>
#include <sys/stat.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

using afm_tools::usage_error;
using afm_tools::die;
using afm_tools::number;

namespace {

const char kUsage[] =
    "usage: afm-scene [options] SCAN\n"
    "\n"
    "Loads a point cloud or mesh (PLY, PCD, OctoMap .bt/.ot), builds afm's voxel\n"
    "scene (occupancy, normals, floor, distance transform) and prints what it found:\n"
    "extent, grid, floor height, and how many poses each built-in skeleton has.\n"
    "\n"
    "options:\n"
    "  -r, --resolution M   voxel edge in metres (default 0.10)\n"
    "      --margin M       free space added around the points, metres (default 1.0)\n"
    "      --min-points N   points a voxel needs to be occupied (default 1)\n"
    "      --floor Z        floor height in metres, instead of estimating it\n"
    "      --sensor X,Y,Z   sensor position: orient normals towards it\n"
    "      --level          first rotate the scan so that its floor is level (for\n"
    "                       reconstructions made without gravity; prints the transform)\n"
    "      --up AXIS        the cloud's up axis, turned onto +z first: x, y, z, -x, -y\n"
    "                       or -z (a depth camera's frame, x right, y down, z forward:\n"
    "                       -y); with --level, floors pitched up to 45 degrees\n"
    "      --save-cloud FILE  write the cloud as the scene was built from it (levelled\n"
    "                       with --level): binary PCD if FILE ends in .pcd, else\n"
    "                       binary PLY\n"
    "      --spacing M      spacing of points sampled on mesh faces (default 0.02)\n"
    "  -o, --out DIR        write plan views: height.png, distance.png, normals.png\n"
    "      --slice H        height above the floor of distance.png (default 0.6)\n"
    "      --json           print the summary as one JSON object\n"
    "  -h, --help           show this help\n"
    "\n"
    "exit status: 0 on success, 1 when the scan cannot be used, 2 on bad usage.\n";

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

} // namespace

int main(int argc, char **argv) {
    afm_tools::program = "afm-scene";
    afm_scene_params_t sp;
    afm_scene_params_default(&sp);
    afm_load_params_t lp;
    afm_load_params_default(&lp);
    afm_render_params_t rp;
    afm_render_params_default(&rp);
    const char *out_dir = nullptr;
    bool json = false, have_sensor = false;
    afm_tools::LevelOptions lo;
    const char *save_cloud = nullptr;
    double sensor[3] = {0, 0, 0};

    enum { kMargin = 256, kMinPoints, kFloor, kSensor, kSpacing, kSlice, kJson, kLevel, kSaveCloud, kUp };
    static const option opts[] = {{"resolution", required_argument, nullptr, 'r'},
                                  {"margin", required_argument, nullptr, kMargin},
                                  {"min-points", required_argument, nullptr, kMinPoints},
                                  {"floor", required_argument, nullptr, kFloor},
                                  {"sensor", required_argument, nullptr, kSensor},
                                  {"spacing", required_argument, nullptr, kSpacing},
                                  {"out", required_argument, nullptr, 'o'},
                                  {"slice", required_argument, nullptr, kSlice},
                                  {"json", no_argument, nullptr, kJson},
                                  {"level", no_argument, nullptr, kLevel},
                                  {"up", required_argument, nullptr, kUp},
                                  {"save-cloud", required_argument, nullptr, kSaveCloud},
                                  {"help", no_argument, nullptr, 'h'},
                                  {nullptr, 0, nullptr, 0}};
    int c;
    while ((c = getopt_long(argc, argv, "r:o:h", opts, nullptr)) != -1) {
        switch (c) {
        case 'r': sp.resolution = number(optarg, "--resolution"); break;
        case kMargin: sp.margin = number(optarg, "--margin"); break;
        case kMinPoints: sp.min_points = static_cast<int>(number(optarg, "--min-points")); break;
        case kFloor: sp.floor_z = number(optarg, "--floor"); break;
        case kSensor:
            if (std::sscanf(optarg, "%lf,%lf,%lf", &sensor[0], &sensor[1], &sensor[2]) != 3)
                usage_error("--sensor needs X,Y,Z, got '%s'", optarg);
            have_sensor = true;
            break;
        case kSpacing: lp.mesh_sample_spacing = number(optarg, "--spacing"); break;
        case 'o': out_dir = optarg; break;
        case kSlice: rp.height = number(optarg, "--slice"); break;
        case kJson: json = true; break;
        case kLevel: lo.level = true; break;
        case kUp:
            if (!lo.parse_up(optarg))
                usage_error("--up: %s", afm_error_detail());
            break;
        case kSaveCloud: save_cloud = optarg; break;
        case 'h': std::fputs(kUsage, stdout); return 0;
        default: std::fputs("Try 'afm-scene --help'.\n", stderr); return 2;
        }
    }
    if (optind != argc - 1)
        usage_error("%s", optind >= argc ? "expected one SCAN file" : "expected exactly one SCAN file");
    const char *path = argv[optind];

    auto t0 = std::chrono::steady_clock::now();
    afm_cloud_t *cloud = nullptr;
    int rc = afm_cloud_load(path, AFM_FORMAT_AUTO, &lp, &cloud);
    if (rc != AFM_OK) {
        std::fprintf(stderr, "afm-scene: %s\n", afm_error_detail());
        return 1;
    }
    const double t_load = seconds_since(t0);
    if (have_sensor && afm_cloud_set_sensor_origin(cloud, sensor) != AFM_OK) {
        std::fprintf(stderr, "afm-scene: bad --sensor\n");
        return 2;
    }
    afm_tools::Levelled levelled;
    if (!afm_tools::level_or_check(cloud, lo, "afm-scene", path, false, &levelled)) {
        afm_cloud_destroy(cloud);
        return 1;
    }
    const auto ends_with = [](const char *s, const char *suffix) {
        const size_t n = std::strlen(s), m = std::strlen(suffix);
        return n >= m && strcasecmp(s + n - m, suffix) == 0;
    };
    const afm_format_t save_format =
        save_cloud && ends_with(save_cloud, ".pcd") ? AFM_FORMAT_PCD_BINARY : AFM_FORMAT_PLY_BINARY_LE;
    if (save_cloud && afm_cloud_save(cloud, save_cloud, save_format) != AFM_OK) {
        std::fprintf(stderr, "afm-scene: %s\n", afm_error_detail());
        afm_cloud_destroy(cloud);
        return 1;
    }
    t0 = std::chrono::steady_clock::now();
    afm_scene_t *scene = afm_scene_create(cloud, &sp);
    if (!scene) {
        std::fprintf(stderr, "afm-scene: %s: %s\n", path, afm_error_detail());
        afm_cloud_destroy(cloud);
        return 1;
    }
    const double t_scene = seconds_since(t0);
    afm_scene_info_t in;
    afm_scene_info(scene, &in);

    // Poses per built-in skeleton at the thesis's defaults (§3.2.6).
    const int nb = afm_skeleton_builtin_count();
    std::string poses_text, poses_json;
    for (int i = 0; i < nb; ++i) {
        afm_skeleton_t sk;
        afm_skeleton_builtin(i, &sk);
        afm_pose_iter_t *it = afm_pose_iter_create(scene, &sk, nullptr, nullptr);
        unsigned long long n = it ? static_cast<unsigned long long>(afm_pose_iter_count(it)) : 0;
        int dims[4] = {0, 0, 0, 0};
        afm_pose_iter_dims(it, dims, nullptr);
        afm_pose_iter_destroy(it);
        char line[160];
        std::snprintf(line, sizeof line, "  %-18s torso %.2f m above floor, %d levels: %llu poses\n", sk.name,
                      static_cast<double>(sk.torso_height), dims[2], n);
        poses_text += line;
        std::snprintf(line, sizeof line, "%s\"%s\": %llu", i ? ", " : "", sk.name, n);
        poses_json += line;
    }

    // Raised seats (afm_scene_seats): what adds torso levels for seated poses.
    const afm_seat_t *seats = nullptr;
    const size_t n_seats = afm_scene_seats(scene, &seats);
    std::string seats_text, seats_json;
    for (size_t i = 0; i < n_seats; ++i) {
        char one[200];
        std::snprintf(one, sizeof one, "             %.2f m high, %.2f m2, x %.2f..%.2f y %.2f..%.2f\n", seats[i].height,
                      seats[i].area, seats[i].min[0], seats[i].max[0], seats[i].min[1], seats[i].max[1]);
        seats_text += one;
        std::snprintf(one, sizeof one, "%s{\"height\": %.4f, \"area\": %.4f, \"min\": [%.4f, %.4f], \"max\": [%.4f, %.4f]}",
                      i ? ", " : "", seats[i].height, seats[i].area, seats[i].min[0], seats[i].min[1], seats[i].max[0],
                      seats[i].max[1]);
        seats_json += one;
    }

    // The floor plane's tilt as loaded (after --up), before any levelling.
    char tilt_buf[96];
    std::string tilt_json = "null", tilt_text = "no floor plane found (afm/level.h)";
    if (levelled.tilt >= 0) {
        std::snprintf(tilt_buf, sizeof tilt_buf, "%.3f", levelled.tilt);
        tilt_json = tilt_buf;
        std::snprintf(tilt_buf, sizeof tilt_buf, "its plane was %.2f degrees off level%s", levelled.tilt,
                      levelled.levelled ? ", levelled" : "");
        tilt_text = tilt_buf;
    }
    if (json) {
        std::printf("{\"file\": \"%s\", \"points\": %llu, \"normals\": \"%s\", "
                    "\"bounds_min\": [%.4f, %.4f, %.4f], \"bounds_max\": [%.4f, %.4f, %.4f], "
                    "\"resolution\": %.4f, \"grid\": [%d, %d, %d], \"origin\": [%.4f, %.4f, %.4f], "
                    "\"occupied\": %llu, \"floor_z\": %.4f, \"floor_estimated\": %s, \"floor_tilt_degrees\": %s, "
                    "\"up\": \"%s\", \"levelled\": %s, "
                    "\"load_s\": %.4f, \"scene_s\": %.4f, \"poses\": {%s}, \"seats\": [%s]}\n",
                    path, static_cast<unsigned long long>(in.n_points), in.normals_from_cloud ? "cloud" : "pca",
                    in.bounds_min[0], in.bounds_min[1], in.bounds_min[2], in.bounds_max[0], in.bounds_max[1],
                    in.bounds_max[2], in.resolution, in.nx, in.ny, in.nz, in.origin[0], in.origin[1], in.origin[2],
                    static_cast<unsigned long long>(in.n_occupied), in.floor_z, in.floor_estimated ? "true" : "false",
                    tilt_json.c_str(), afm_up_name(levelled.up), levelled.levelled ? "true" : "false", t_load, t_scene, poses_json.c_str(), seats_json.c_str());
    } else {
        std::printf("%s\n", path);
        std::printf("  points     %llu (normals from %s), loaded in %.3f s\n",
                    static_cast<unsigned long long>(in.n_points),
                    in.normals_from_cloud ? "the file" : "local PCA", t_load);
        std::printf("  extent     x %.2f..%.2f  y %.2f..%.2f  z %.2f..%.2f m\n", in.bounds_min[0], in.bounds_max[0],
                    in.bounds_min[1], in.bounds_max[1], in.bounds_min[2], in.bounds_max[2]);
        std::printf("  grid       %d x %d x %d voxels of %.3f m, origin (%.2f, %.2f, %.2f), %llu occupied\n", in.nx,
                    in.ny, in.nz, in.resolution, in.origin[0], in.origin[1], in.origin[2],
                    static_cast<unsigned long long>(in.n_occupied));
        std::printf("  floor      z = %.3f m (%s); %s\n", in.floor_z, in.floor_estimated ? "estimated" : "given",
                    tilt_text.c_str());
        std::printf("  built in   %.3f s (voxels, normals, floor, distance transform)\n", t_scene);
        std::printf("  seats      %zu raised (small up-facing surfaces 0.30-0.85 m high)\n%s", n_seats,
                    seats_text.c_str());
        std::printf("  poses per affordance (63 headings; 3 torso heights, and one per raised seat for\n"
                    "  the seated ones):\n%s", poses_text.c_str());
    }

    int status = 0;
    if (out_dir) {
        if (mkdir(out_dir, 0777) != 0 && errno != EEXIST) {
            std::fprintf(stderr, "afm-scene: cannot create %s: %s\n", out_dir, std::strerror(errno));
            status = 1;
        }
        const struct {
            afm_scene_view_t view;
            const char *name;
        } views[] = {{AFM_VIEW_HEIGHT, "height.png"}, {AFM_VIEW_DISTANCE, "distance.png"}, {AFM_VIEW_NORMALS, "normals.png"}};
        for (const auto &v : views) {
            if (status)
                break;
            std::string file = std::string(out_dir) + "/" + v.name;
            if (afm_render_scene_png(scene, v.view, &rp, file.c_str()) != AFM_OK) {
                std::fprintf(stderr, "afm-scene: %s\n", afm_error_detail());
                status = 1;
            } else if (!json) {
                std::printf("  wrote      %s\n", file.c_str());
            }
        }
    }
    afm_scene_destroy(scene);
    afm_cloud_destroy(cloud);
    return status;
}
