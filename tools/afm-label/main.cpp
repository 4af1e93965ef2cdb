// afm-label: expand region labels into ground-truth poses for any scan
// (thesis §3.3.2). A person marks rectangles on a real scan — where hips may
// be, where feet may be, where hands work — and gets exact ground truth.
#include "afm/afm.h"

#include "../common/level_option.h"
#include "../common/cli.h"

#include <getopt.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

using afm_tools::usage_error;
using afm_tools::die_detail;
using afm_tools::number;

namespace {

const char kUsage[] =
    "usage: afm-label [options] --labels LABELS.json SCAN\n"
    "\n"
    "Expands the region labels of LABELS.json (docs/labels.md) into the positive\n"
    "poses of every affordance on SCAN's pose grid: a pose is positive when its\n"
    "hips are in a label's hips region, its feet in the feet region, a hand on the\n"
    "work surface (if the label has one), and no other joint collides with the\n"
    "scene; poses only don't-care labels accept are ignored (neither). Prints, per\n"
    "affordance, the positive, negative and ignored pose counts.\n"
    "\n"
    "options:\n"
    "  -l, --labels FILE      region labels to expand (required)\n"
    "  -o, --out FILE         write the labels with their expanded poses here\n"
    "  -p, --plan PNG         draw the labels and ground-truth torsos over the scan\n"
    "  -t, --templates FILE   skeleton templates (docs/skeletons.md; default: built-in)\n"
    "  -r, --resolution M     voxel edge in metres (default 0.10)\n"
    "      --floor Z          floor height in metres, instead of estimating it\n"
    "      --level            first rotate the scan so that its floor is level (the\n"
    "                         labels must be in the levelled frame: afm-scan2cad --level)\n"
    AFM_TOOLS_UP_HELP
    "      --theta-steps N    headings per position (default 63)\n"
    "      --z-levels N       torso levels above and below the nominal one (default 1)\n"
    "  -h, --help             show this help\n"
    "\n"
    "exit status: 0 on success, 1 when an input cannot be used, 2 on bad usage.\n";

} // namespace

int main(int argc, char **argv) {
    afm_tools::program = "afm-label";
    const char *labels_path = nullptr, *out_path = nullptr, *plan_path = nullptr, *templates_path = nullptr;
    afm_scene_params_t sp;
    afm_scene_params_default(&sp);
    afm_pose_grid_t grid;
    afm_pose_grid_default(&grid);
    afm_tools::LevelOptions lo;
    enum { kFloor = 256, kTheta, kZ, kLevel, kUp };
    static const option opts[] = {{"labels", required_argument, nullptr, 'l'},
                                  {"out", required_argument, nullptr, 'o'},
                                  {"plan", required_argument, nullptr, 'p'},
                                  {"templates", required_argument, nullptr, 't'},
                                  {"resolution", required_argument, nullptr, 'r'},
                                  {"floor", required_argument, nullptr, kFloor},
                                  {"theta-steps", required_argument, nullptr, kTheta},
                                  {"z-levels", required_argument, nullptr, kZ},
                                  {"level", no_argument, nullptr, kLevel},
                                  {"up", required_argument, nullptr, kUp},
                                  {"help", no_argument, nullptr, 'h'},
                                  {nullptr, 0, nullptr, 0}};
    int c;
    while ((c = getopt_long(argc, argv, "l:o:p:t:r:h", opts, nullptr)) != -1) {
        switch (c) {
        case 'l': labels_path = optarg; break;
        case 'o': out_path = optarg; break;
        case 'p': plan_path = optarg; break;
        case 't': templates_path = optarg; break;
        case 'r': sp.resolution = number(optarg, "--resolution"); break;
        case kFloor: sp.floor_z = number(optarg, "--floor"); break;
        case kTheta: grid.theta_steps = static_cast<int>(number(optarg, "--theta-steps")); break;
        case kZ: grid.z_levels = static_cast<int>(number(optarg, "--z-levels")); break;
        case kLevel: lo.level = true; break;
        case kUp:
            if (!lo.parse_up(optarg))
                usage_error(std::string("--up: ") + afm_error_detail());
            break;
        case 'h': std::fputs(kUsage, stdout); return 0;
        default: std::fputs("Try 'afm-label --help'.\n", stderr); return 2;
        }
    }
    if (!labels_path)
        usage_error("--labels is required");
    if (optind != argc - 1)
        usage_error("expected exactly one SCAN file");
    const char *scan = argv[optind];

    std::vector<afm_skeleton_t> templates(16);
    int n_templates = 0;
    if (templates_path) {
        if (afm_skeleton_load(templates_path, templates.data(), static_cast<int>(templates.size()), &n_templates) != AFM_OK)
            die_detail("templates");
    } else {
        n_templates = afm_skeleton_builtin_count();
        for (int i = 0; i < n_templates; ++i)
            afm_skeleton_builtin(i, &templates[i]);
    }

    afm_labels_t *labels = nullptr;
    if (afm_labels_load(labels_path, &labels) != AFM_OK)
        die_detail("labels");
    afm_cloud_t *cloud = nullptr;
    if (afm_cloud_load(scan, AFM_FORMAT_AUTO, nullptr, &cloud) != AFM_OK)
        die_detail("scan");
    if (!afm_tools::level_or_check(cloud, lo, "afm-label", scan, false))
        return 1;
    afm_scene_t *scene = afm_scene_create(cloud, &sp);
    if (!scene)
        die_detail(scan);
    std::fprintf(stderr, "afm-label: expanding %zu region labels over %s\n", afm_labels_region_count(labels), scan);
    if (afm_labels_expand(labels, scene, templates.data(), n_templates, &grid) != AFM_OK)
        die_detail("expanding labels");

    // Table 4.1 of the thesis: positive and negative poses per affordance.
    std::printf("%-18s %8s %10s %12s %10s %8s\n", "affordance", "regions", "positive", "negative", "neg:pos",
                "ignored");
    for (int i = 0; i < n_templates; ++i) {
        size_t regions = 0;
        for (size_t r = 0; r < afm_labels_region_count(labels); ++r) {
            afm_region_label_t l;
            afm_labels_region(labels, r, &l);
            regions += std::string(l.affordance) == templates[i].name;
        }
        const afm_pose_t *p;
        size_t pos = 0, ignored = 0;
        afm_labels_poses(labels, templates[i].name, &p, &pos);
        afm_labels_ignored(labels, templates[i].name, &p, &ignored);
        afm_pose_iter_t *it = afm_pose_iter_create(scene, &templates[i], nullptr, &grid);
        const unsigned long long all = it ? afm_pose_iter_count(it) : 0;
        afm_pose_iter_destroy(it);
        const unsigned long long neg = all - pos - ignored;
        if (pos)
            std::printf("%-18s %8zu %10zu %12llu %10.0f %8zu\n", templates[i].name, regions, pos, neg,
                        static_cast<double>(neg) / static_cast<double>(pos), ignored);
        else
            std::printf("%-18s %8zu %10zu %12llu %10s %8zu\n", templates[i].name, regions, pos, neg, "-", ignored);
    }

    int status = 0;
    if (out_path && afm_labels_save(labels, scan, out_path) != AFM_OK) {
        std::fprintf(stderr, "afm-label: %s\n", afm_error_detail());
        status = 1;
    }
    // At least ~600 pixels across, so that small scans stay legible.
    afm_scene_info_t info;
    afm_scene_info(scene, &info);
    afm_render_params_t rp;
    afm_render_params_default(&rp);
    rp.pixels_per_voxel = std::max(rp.pixels_per_voxel, std::min(64, 600 / std::max(1, info.nx)));
    if (plan_path && afm_render_labels_png(scene, labels, &rp, plan_path) != AFM_OK) {
        std::fprintf(stderr, "afm-label: %s\n", afm_error_detail());
        status = 1;
    }
    afm_scene_destroy(scene);
    afm_cloud_destroy(cloud);
    afm_labels_destroy(labels);
    return status;
}
