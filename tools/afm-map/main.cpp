// afm-map: the affordance map of a scan (thesis §1.4, §8.1.1) — every pose
// scored for every affordance of a model, written as grids, the skeleton map
// and pictures for people.
#include "afm/afm.h"
#include "afm/map.h"
#include "afm/render.h"

#include "../common/level_option.h"
#include "../common/cli.h"

#include <getopt.h>

#include <chrono>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

using afm_tools::usage_error;
using afm_tools::die_detail;
using afm_tools::number;

namespace {

const char kUsage[] =
    "usage: afm-map --model MODEL --out DIR [options] SCAN\n"
    "\n"
    "Scores every pose (x, y, z, theta) of SCAN (PLY, PCD, OctoMap .bt/.ot) for\n"
    "every affordance of MODEL and writes the affordance map into DIR:\n"
    "  skeletons.json            per affordance, the skeleton map (positives after\n"
    "                            non-maximum suppression) and every positive\n"
    "                            (x, y, theta) cell after the max over z\n"
    "  <affordance>.grid         likelihood, best score, best theta and z per\n"
    "                            cell (binary, checksummed; docs/formats.md)\n"
    "  <affordance>-likelihood.png   the likelihood as a 16-bit grey PNG\n"
    "  skeletons.png             the skeleton map over a top view (Fig. 3.9)\n"
    "  <affordance>-score.png    the decision function with contours (Fig. 3.10)\n"
    "  skeletons.ply             skeletons as 3D line segments with the scan\n"
    "                            (MeshLab, CloudCompare; Fig. 3.11)\n"
    "  level.json                the scan's up axis, floor tilt and the transform\n"
    "                            from the scan's frame to the map's (--up, --level)\n"
    "\n"
    "options:\n"
    "  -m, --model FILE       the model (e.g. data/models/default.afm; required)\n"
    "  -o, --out DIR          output directory, created if missing (required)\n"
    "      --region X0,Y0,X1,Y1   map only this rectangle of the floor, metres\n"
    "  -j, --threads N        threads (default: every core; same result for any N)\n"
    "      --nms R            metres between skeletons of the skeleton map (default 0.5)\n"
    "      --check-collisions test each skeleton's limbs in 3D against the scan (FCL)\n"
    "      --drop-collisions  ... and leave colliding skeletons out\n"
    "      --no-seat-levels   pose seated skeletons in the template's band of torso\n"
    "                         heights only, not also on raised seats (the thesis)\n"
    "      --no-pictures      write the data files only\n"
    "      --ppv N            picture pixels per voxel (default 6)\n"
    "  -r, --resolution M     voxel edge in metres (default 0.10)\n"
    "      --floor Z          floor height in metres, instead of estimating it\n"
    "      --level            first rotate the scan so that its floor is level (for\n"
    "                         reconstructions made without gravity; the map is then\n"
    "                         in the levelled frame, and the transform is printed)\n"
    AFM_TOOLS_UP_HELP
    "      --unseen-free      a scan with a sensor origin (one view, e.g. a PCD's\n"
    "                         VIEWPOINT): count the space its rays never reached as\n"
    "                         free, not unseen (default: no skeleton with a joint there)\n"
    "      --bounds-quantum M grow the scan's box to multiples of M metres, as afmd\n"
    "                         does (default 0; afmd's default is 1)\n"
    "  -q, --quiet            print nothing but errors\n"
    "  -h, --help             show this help\n"
    "\n"
    "exit status: 0 on success, 1 when an input cannot be used, 2 on bad usage.\n";

struct Clock {
    std::chrono::steady_clock::time_point t0 = std::chrono::steady_clock::now();
    double ms() {
        const auto t = std::chrono::steady_clock::now();
        const double d = std::chrono::duration<double, std::milli>(t - t0).count();
        t0 = t;
        return d;
    }
};

// DIR/level.json: how the map's frame relates to the scan's (--up,
// --level), so that results can be mapped back: map = T · scan.
void write_level_json(const std::string &path, const char *scan, const afm_tools::Levelled &l) {
    const std::string tmp = path + ".tmp";
    FILE *f = std::fopen(tmp.c_str(), "w");
    const auto fail = [&] {
        std::fprintf(stderr, "afm-map: %s: %s\n", path.c_str(), std::strerror(errno));
        std::exit(1);
    };
    if (!f)
        fail();
    std::string name;
    for (const char *c = scan; *c; ++c) {
        if (*c == '"' || *c == '\\')
            name += '\\';
        if (static_cast<unsigned char>(*c) >= 0x20)
            name += *c;
    }
    std::fprintf(f, "{\n  \"scan\": \"%s\",\n  \"up\": \"%s\",\n  \"levelled\": %s,\n", name.c_str(),
                 afm_up_name(l.up), l.levelled ? "true" : "false");
    if (l.tilt >= 0)
        std::fprintf(f, "  \"floor_tilt_degrees\": %.3f,\n", l.tilt);
    else
        std::fprintf(f, "  \"floor_tilt_degrees\": null,\n");
    std::fprintf(f, "  \"transform\": [");
    for (int i = 0; i < 16; ++i)
        std::fprintf(f, "%s%.9g", i ? ", " : "", l.transform[i]);
    std::fprintf(f, "],\n  \"transform_is\": \"row-major 4x4, map = T * scan\"\n}\n");
    if (std::fclose(f) != 0 || std::rename(tmp.c_str(), path.c_str()) != 0)
        fail();
}

} // namespace

int main(int argc, char **argv) {
    afm_tools::program = "afm-map";
    const char *model_path = nullptr, *out_dir = nullptr;
    bool quiet = false, pictures = true, region = false;
    afm_tools::LevelOptions lo;
    double region_min[2] = {0, 0}, region_max[2] = {0, 0};
    afm_scene_params_t sp;
    afm_scene_params_default(&sp);
    afm_map_params_t mp;
    afm_map_params_default(&mp);
    afm_render_params_t rp;
    afm_render_params_default(&rp);
    enum { kRegion = 256, kNms, kCheck, kDrop, kNoPictures, kPpv, kFloor, kQuantum, kLevel, kNoSeats, kUp, kUnseenFree };
    static const option opts[] = {{"model", required_argument, nullptr, 'm'},
                                  {"out", required_argument, nullptr, 'o'},
                                  {"region", required_argument, nullptr, kRegion},
                                  {"threads", required_argument, nullptr, 'j'},
                                  {"nms", required_argument, nullptr, kNms},
                                  {"check-collisions", no_argument, nullptr, kCheck},
                                  {"no-seat-levels", no_argument, nullptr, kNoSeats},
                                  {"drop-collisions", no_argument, nullptr, kDrop},
                                  {"no-pictures", no_argument, nullptr, kNoPictures},
                                  {"ppv", required_argument, nullptr, kPpv},
                                  {"resolution", required_argument, nullptr, 'r'},
                                  {"floor", required_argument, nullptr, kFloor},
                                  {"bounds-quantum", required_argument, nullptr, kQuantum},
                                  {"level", no_argument, nullptr, kLevel},
                                  {"up", required_argument, nullptr, kUp},
                                  {"unseen-free", no_argument, nullptr, kUnseenFree},
                                  {"quiet", no_argument, nullptr, 'q'},
                                  {"help", no_argument, nullptr, 'h'},
                                  {nullptr, 0, nullptr, 0}};
    int c;
    while ((c = getopt_long(argc, argv, "m:o:j:r:qh", opts, nullptr)) != -1) {
        switch (c) {
        case 'm': model_path = optarg; break;
        case 'o': out_dir = optarg; break;
        case kRegion: {
            double v[4];
            char extra;
            if (std::sscanf(optarg, "%lf,%lf,%lf,%lf%c", &v[0], &v[1], &v[2], &v[3], &extra) != 4)
                usage_error(std::string("--region needs X0,Y0,X1,Y1, got '") + optarg + "'");
            region_min[0] = v[0], region_min[1] = v[1], region_max[0] = v[2], region_max[1] = v[3];
            region = true;
            break;
        }
        case 'j': mp.nthreads = static_cast<int>(number(optarg, "--threads")); break;
        case kNms: mp.nms_radius = number(optarg, "--nms"); break;
        case kCheck: mp.check_collisions = 1; break;
        case kNoSeats: mp.seat_levels = 0; break;
        case kDrop: mp.check_collisions = mp.drop_collisions = 1; break;
        case kNoPictures: pictures = false; break;
        case kPpv: rp.pixels_per_voxel = static_cast<int>(number(optarg, "--ppv")); break;
        case 'r': sp.resolution = number(optarg, "--resolution"); break;
        case kFloor: sp.floor_z = number(optarg, "--floor"); break;
        case kQuantum: sp.bounds_quantum = number(optarg, "--bounds-quantum"); break;
        case kLevel: lo.level = true; break;
        case kUnseenFree: sp.unseen_unknown = 0; break;
        case kUp:
            if (!lo.parse_up(optarg))
                usage_error(std::string("--up: ") + afm_error_detail());
            break;
        case 'q': quiet = true; break;
        case 'h': std::fputs(kUsage, stdout); return 0;
        default: usage_error("unknown option");
        }
    }
    if (optind != argc - 1)
        usage_error(optind >= argc ? "give one SCAN" : "give exactly one SCAN");
    if (!model_path)
        usage_error("--model is required");
    if (!out_dir)
        usage_error("--out is required");
    const char *scan_path = argv[optind];
    auto say = [&](const char *fmt, auto... args) {
        if (!quiet) {
            std::printf(fmt, args...);
            std::fflush(stdout);
        }
    };

    Clock clock;
    afm_model_t *model = nullptr;
    if (afm_model_load(model_path, &model) != AFM_OK)
        die_detail(model_path);
    afm_cloud_t *cloud = nullptr;
    if (afm_cloud_load(scan_path, AFM_FORMAT_AUTO, nullptr, &cloud) != AFM_OK)
        die_detail(scan_path);
    say("loaded %s (%zu points) and %s (%zu affordances) in %.0f ms\n", scan_path, afm_cloud_size(cloud), model_path,
        afm_model_count(model), clock.ms());
    afm_tools::Levelled levelled;
    if (!afm_tools::level_or_check(cloud, lo, "afm-map", scan_path, quiet, &levelled))
        return 1;
    afm_scene_t *scene = afm_scene_create(cloud, &sp);
    if (!scene)
        die_detail(scan_path);
    afm_scene_info_t info;
    afm_scene_info(scene, &info);
    say("scene %d x %d x %d voxels, floor at z = %.3f m, in %.0f ms\n", info.nx, info.ny, info.nz, info.floor_z,
        clock.ms());
    afm_map_t *map = nullptr;
    if (afm_map_infer(model, scene, region ? region_min : nullptr, region ? region_max : nullptr, &mp, &map) !=
        AFM_OK)
        die_detail("inference");
    const double infer_ms = clock.ms();
    uint64_t poses = 0;
    for (size_t a = 0; a < afm_map_count(map); ++a) {
        int d[3];
        afm_map_volume(map, a, d);
        afm_model_affordance_t ma;
        afm_model_get(model, static_cast<size_t>(afm_model_find(model, afm_map_name(map, a))), &ma);
        poses += static_cast<uint64_t>(d[0]) * d[1] * d[2] * (2 * ma.z_levels + 1);
    }
    say("scored %llu poses in %.0f ms (%.1f M poses/s)\n", static_cast<unsigned long long>(poses), infer_ms,
        poses / infer_ms / 1e3);
    for (size_t a = 0; a < afm_map_count(map); ++a) {
        const afm_map_skeleton_t *s;
        size_t np, ns;
        afm_map_positives(map, a, &s, &np);
        afm_map_skeletons(map, a, &s, &ns);
        size_t collide = 0;
        float best = 0;
        for (size_t i = 0; i < ns; ++i) {
            collide += s[i].collides ? 1 : 0;
            best = std::fmax(best, s[i].probability);
        }
        say("  %-18s %7zu positive cells, %4zu skeletons (best P = %.2f)", afm_map_name(map, a), np, ns, best);
        if (mp.check_collisions)
            say(", %zu %s", collide, mp.drop_collisions ? "dropped" : "colliding");
        say("\n");
    }
    if (afm_map_save(map, out_dir) != AFM_OK)
        die_detail(out_dir);
    const std::string dir(out_dir);
    write_level_json(dir + "/level.json", scan_path, levelled);
    if (afm_map_save_ply(map, cloud, (dir + "/skeletons.ply").c_str()) != AFM_OK)
        die_detail(dir + "/skeletons.ply");
    if (pictures) {
        if (afm_render_map_png(scene, map, -1, AFM_MAP_VIEW_SKELETONS, &rp, (dir + "/skeletons.png").c_str()) != AFM_OK)
            die_detail(dir + "/skeletons.png");
        for (size_t a = 0; a < afm_map_count(map); ++a) {
            const std::string path = dir + "/" + afm_map_name(map, a) + "-score.png";
            if (afm_render_map_png(scene, map, static_cast<int>(a), AFM_MAP_VIEW_SCORE, &rp, path.c_str()) != AFM_OK)
                die_detail(path);
        }
    }
    say("wrote %s/ in %.0f ms\n", out_dir, clock.ms());
    afm_map_destroy(map);
    afm_scene_destroy(scene);
    afm_cloud_destroy(cloud);
    afm_model_destroy(model);
    return 0;
}
