// afm-synth: synthetic furnished rooms with exact ground truth. Writes the
// simulated scan (PLY and PCD), the region labels expanded into positive
// poses (labels.json) and a plan view; --benchmark writes a fixed set of
// rooms and prints each affordance's class imbalance, as the thesis's
// Table 4.1 does for its real scans.
#include "afm/afm.h"
#include "afm/synth.h"
#include "../common/cli.h"

#include <getopt.h>
#include <sys/stat.h>

#include <cerrno>
#include <chrono>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

using afm_tools::usage_error;
using afm_tools::die;
using afm_tools::integer;

namespace {

const char kUsage[] =
    "usage: afm-synth [options] --out DIR\n"
    "       afm-synth [options] --benchmark DIR\n"
    "\n"
    "Generates a furnished room, simulates an RGB-D scan of it and derives ground-truth\n"
    "region labels from its furniture, expanded into positive poses of the built-in\n"
    "skeletons over the scene built from the scan (docs/synth.md). Writes DIR/room.ply\n"
    "(binary), DIR/room.pcd (binary), DIR/labels.json and DIR/plan.png.\n"
    "\n"
    "options:\n"
    "  -k, --kind KIND        office, living, workshop or kitchen (default office)\n"
    "  -s, --seed N           seed of every random choice (default 1)\n"
    "  -o, --out DIR          write one room into DIR (created if missing)\n"
    "      --benchmark DIR    write the benchmark set into DIR/<kind>-<NN>/ and print\n"
    "                         the class imbalance of each affordance over it: for each\n"
    "                         kind in order office, living, workshop, kitchen, rooms\n"
    "                         with seeds 0 .. N-1 (N = --count)\n"
    "      --count N          rooms per kind in --benchmark (default 6: 24 rooms)\n"
    "      --no-ply, --no-pcd skip writing that file\n"
    "      --ppm N            plan view pixels per metre (default 80)\n"
    "      --max-points N     keep a random N of the scan's points (as sparse as the\n"
    "                         50 000-point real rooms; labels unchanged; default: all)\n"
    "      --swivel P         office chairs at desks stand swivelled 25-80 degrees with\n"
    "                         probability P, their labels still facing the desk\n"
    "                         (default 0)\n"
    "      --real-heights     seats 0.36-0.52 m and desk and table tops 0.62-0.84 m\n"
    "                         high, as measured on real rooms (default: standard\n"
    "                         furniture, 0.42-0.47 and 0.70-0.76 m)\n"
    "      --bar-stools       label the bar stools at kitchen islands sitting-working\n"
    "                         (seats 0.62-0.72 m, reached by the pose grid's seat\n"
    "                         levels; default: stools unlabelled)\n"
    "      --chair-gap MIN:MAX  a chair pushed to a desk or table stands with its seat's\n"
    "                         front MIN-MAX m from the edge (default 0.10:0.18, drawn\n"
    "                         up to work; 0:0.40 spreads them as unused chairs stand,\n"
    "                         up to the real label rule's reach)\n"
    "      --single-view K    the cloud is camera frame K of the walk alone (0, 1, ...;\n"
    "                         6 per stop): one RGB-D frame, the camera as sensor\n"
    "                         origin, which room.pcd keeps (room.ply does not);\n"
    "                         labels as for the whole walk, over this view's scene\n"
    "      --camera-frame     with --single-view: write only room.pcd, in the camera's\n"
    "                         frame (x right, y down, z forward), as its driver gives it\n"
    "  -q, --quiet            no progress on stderr\n"
    "  -h, --help             show this help\n"
    "\n"
    "exit status: 0 on success, 1 when generation or writing fails, 2 on bad usage.\n";

// mkdir -p.
bool make_dir(const std::string &d) {
    for (size_t i = 1; i < d.size(); ++i)
        if (d[i] == '/')
            mkdir(d.substr(0, i).c_str(), 0777);
    if (mkdir(d.c_str(), 0777) == 0 || errno == EEXIST)
        return true;
    std::fprintf(stderr, "afm-synth: cannot create %s: %s\n", d.c_str(), std::strerror(errno));
    return false;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

const char *const kAffordances[3] = {"sitting-relaxing", "sitting-working", "standing-working"};

struct Options {
    afm_room_kind_t kind = AFM_ROOM_OFFICE;
    uint64_t seed = 1;
    bool ply = true, pcd = true, quiet = false;
    int ppm = 80;
    uint64_t max_points = 0; // afm_synth_params_t.max_points
    double swivel = 0;       // afm_synth_params_t.swivel
    bool real_heights = false; // afm_synth_params_t.real_heights
    bool bar_stools = false;   // afm_synth_params_t.bar_stools
    int single_view = -1;      // afm_synth_params_t.single_view
    double chair_gap_min = 0.10, chair_gap_max = 0.18; // afm_synth_params_t.chair_gap_*
    bool camera_frame = false; // write the single view's cloud in its camera's frame
};

// Positives and all poses of the grid, per affordance, for one room.
struct Counts {
    uint64_t pos[3] = {0, 0, 0}, all[3] = {0, 0, 0};
};

bool fail_msg(const char *what, const std::string &path, int rc) {
    std::fprintf(stderr, "afm-synth: %s %s: %s (%s)\n", what, path.c_str(), afm_strerror(rc), afm_error_detail());
    return false;
}

// --camera-frame: the single view's cloud as its camera's driver gives it
// (x right, y down, z forward, the camera at the origin), into
// dir/room.pcd only: labels in that frame would mean nothing.
bool write_camera_frame(afm_synth_room_t *room, const std::string &dir, const Options &o) {
    double T[16];
    afm_cloud_t *c = nullptr;
    int rc = afm_synth_room_view_camera(room, T);
    const afm_cloud_t *cloud = afm_synth_room_cloud(room);
    if (rc == AFM_OK)
        c = afm_cloud_create(afm_cloud_points(cloud), nullptr, afm_cloud_size(cloud));
    bool ok = rc == AFM_OK && c;
    if (!ok)
        fail_msg("cannot make the camera-frame cloud of", dir, rc == AFM_OK ? AFM_ENOMEM : rc);
    double eye[3]; // the camera, which the transform takes to the origin
    if (ok && afm_cloud_sensor_origin(cloud, eye) == AFM_OK)
        afm_cloud_set_sensor_origin(c, eye);
    if (ok && ((rc = afm_cloud_transform(c, T)) != AFM_OK ||
               (rc = afm_cloud_save(c, (dir + "/room.pcd").c_str(), AFM_FORMAT_PCD_BINARY)) != AFM_OK))
        ok = fail_msg("cannot write", dir + "/room.pcd", rc);
    if (ok && !o.quiet)
        std::fprintf(stderr, "afm-synth: camera frame %d: %zu points in the camera's frame -> %s/room.pcd\n",
                     o.single_view, afm_cloud_size(c), dir.c_str());
    afm_cloud_destroy(c);
    afm_synth_room_destroy(room);
    return ok;
}

// Generates, labels, expands and writes one room into dir.
bool one_room(const Options &o, afm_room_kind_t kind, uint64_t seed, const std::string &dir, Counts &counts) {
    const auto t0 = std::chrono::steady_clock::now();
    afm_synth_params_t p;
    afm_synth_params_default(&p);
    p.kind = kind;
    p.seed = seed;
    p.max_points = o.max_points;
    p.swivel = o.swivel;
    p.real_heights = o.real_heights ? 1 : 0;
    p.bar_stools = o.bar_stools ? 1 : 0;
    p.single_view = o.single_view;
    p.chair_gap_min = o.chair_gap_min;
    p.chair_gap_max = o.chair_gap_max;
    afm_synth_room_t *room = afm_synth_room_create(&p);
    if (!room)
        return fail_msg("cannot generate room", dir, AFM_EINVAL);
    if (o.camera_frame)
        return write_camera_frame(room, dir, o);
    afm_synth_info_t info;
    afm_synth_room_info(room, &info);
    const double t_gen = seconds_since(t0);
    const afm_cloud_t *cloud = afm_synth_room_cloud(room);
    bool ok = true;
    afm_labels_t *labels = afm_labels_create();
    afm_scene_t *scene = nullptr;
    afm_skeleton_t sk[3];
    int rc;
    if (!labels) {
        ok = fail_msg("out of memory for", dir, AFM_ENOMEM);
        goto done;
    }
    if ((rc = afm_synth_room_labels(room, labels)) != AFM_OK) {
        ok = fail_msg("cannot label", dir, rc);
        goto done;
    }
    scene = afm_scene_create(cloud, nullptr);
    if (!scene) {
        ok = fail_msg("cannot build the scene of", dir, AFM_EINVAL);
        goto done;
    }
    for (int i = 0; i < 3; ++i)
        afm_skeleton_builtin_by_name(kAffordances[i], &sk[i]);
    if ((rc = afm_labels_expand(labels, scene, sk, 3, nullptr)) != AFM_OK) {
        ok = fail_msg("cannot expand the labels of", dir, rc);
        goto done;
    }
    for (int i = 0; i < 3; ++i) {
        const afm_pose_t *poses;
        size_t n = 0;
        afm_labels_poses(labels, kAffordances[i], &poses, &n);
        afm_pose_iter_t *it = afm_pose_iter_create(scene, &sk[i], nullptr, nullptr);
        counts.pos[i] = n;
        counts.all[i] = it ? afm_pose_iter_count(it) : 0;
        afm_pose_iter_destroy(it);
    }
    if (o.ply && (rc = afm_cloud_save(cloud, (dir + "/room.ply").c_str(), AFM_FORMAT_PLY_BINARY_LE)) != AFM_OK)
        ok = fail_msg("cannot write", dir + "/room.ply", rc);
    if (ok && o.pcd && (rc = afm_cloud_save(cloud, (dir + "/room.pcd").c_str(), AFM_FORMAT_PCD_BINARY)) != AFM_OK)
        ok = fail_msg("cannot write", dir + "/room.pcd", rc);
    if (ok && (rc = afm_labels_save(labels, "room.ply", (dir + "/labels.json").c_str())) != AFM_OK)
        ok = fail_msg("cannot write", dir + "/labels.json", rc);
    if (ok && (rc = afm_synth_render_png(room, labels, o.ppm, (dir + "/plan.png").c_str())) != AFM_OK)
        ok = fail_msg("cannot write", dir + "/plan.png", rc);
    if (ok && !o.quiet)
        std::fprintf(stderr,
                     "afm-synth: %s seed %" PRIu64 ": %.1f x %.1f m, %zu items, %zu points (%zu views), %zu labels, "
                     "positives %" PRIu64 "/%" PRIu64 "/%" PRIu64 "; generated in %.2f s, %.2f s in all -> %s\n",
                     afm_room_kind_name(kind), seed, info.size_x, info.size_y, info.n_items, info.n_points,
                     info.n_viewpoints, afm_labels_region_count(labels), counts.pos[0], counts.pos[1], counts.pos[2],
                     t_gen, seconds_since(t0), dir.c_str());
done:
    afm_scene_destroy(scene);
    afm_labels_destroy(labels);
    afm_synth_room_destroy(room);
    return ok;
}

std::string ratio(uint64_t pos, uint64_t neg) {
    char buf[64];
    if (pos == 0)
        std::snprintf(buf, sizeof buf, "-");
    else
        std::snprintf(buf, sizeof buf, "1:%.0f", static_cast<double>(neg) / static_cast<double>(pos));
    return buf;
}

} // namespace

int main(int argc, char **argv) {
    afm_tools::program = "afm-synth";
    Options o;
    const char *out_dir = nullptr, *bench_dir = nullptr;
    long count = 6;
    enum { kBench = 256, kCount, kNoPly, kNoPcd, kPpm, kMaxPoints, kSwivel, kRealHeights, kBarStools, kSingleView, kCameraFrame, kChairGap };
    static const option opts[] = {{"kind", required_argument, nullptr, 'k'},
                                  {"seed", required_argument, nullptr, 's'},
                                  {"out", required_argument, nullptr, 'o'},
                                  {"benchmark", required_argument, nullptr, kBench},
                                  {"count", required_argument, nullptr, kCount},
                                  {"no-ply", no_argument, nullptr, kNoPly},
                                  {"no-pcd", no_argument, nullptr, kNoPcd},
                                  {"ppm", required_argument, nullptr, kPpm},
                                  {"max-points", required_argument, nullptr, kMaxPoints},
                                  {"swivel", required_argument, nullptr, kSwivel},
                                  {"real-heights", no_argument, nullptr, kRealHeights},
                                  {"bar-stools", no_argument, nullptr, kBarStools},
                                  {"single-view", required_argument, nullptr, kSingleView},
                                  {"camera-frame", no_argument, nullptr, kCameraFrame},
                                  {"chair-gap", required_argument, nullptr, kChairGap},
                                  {"quiet", no_argument, nullptr, 'q'},
                                  {"help", no_argument, nullptr, 'h'},
                                  {nullptr, 0, nullptr, 0}};
    int c;
    while ((c = getopt_long(argc, argv, "k:s:o:qh", opts, nullptr)) != -1) {
        switch (c) {
        case 'k':
            if (afm_room_kind_from_name(optarg, &o.kind) != AFM_OK)
                usage_error("unknown --kind '%s' (office, living, workshop, kitchen)", optarg);
            break;
        case 's': {
            char *end = nullptr;
            errno = 0;
            unsigned long long v = std::strtoull(optarg, &end, 10);
            if (end == optarg || *end || errno || optarg[0] == '-')
                usage_error("--seed needs a non-negative integer, not '%s'", optarg);
            o.seed = v;
            break;
        }
        case 'o': out_dir = optarg; break;
        case kBench: bench_dir = optarg; break;
        case kCount: count = integer(optarg, "--count", 1, 1000); break;
        case kNoPly: o.ply = false; break;
        case kNoPcd: o.pcd = false; break;
        case kPpm: o.ppm = static_cast<int>(integer(optarg, "--ppm", 10, 400)); break;
        case kRealHeights: o.real_heights = true; break;
        case kBarStools: o.bar_stools = true; break;
        case kSingleView: o.single_view = static_cast<int>(integer(optarg, "--single-view", 0, 100000)); break;
        case kCameraFrame: o.camera_frame = true; break;
        case kSwivel: {
            char *end = nullptr;
            o.swivel = std::strtod(optarg, &end);
            if (end == optarg || *end || !(o.swivel >= 0 && o.swivel <= 1))
                usage_error("--swivel needs a probability in [0, 1], not '%s'", optarg);
            break;
        }
        case kChairGap: {
            char *end = nullptr;
            o.chair_gap_min = std::strtod(optarg, &end);
            if (end == optarg || *end != ':')
                usage_error("--chair-gap needs MIN:MAX in metres, not '%s'", optarg);
            const char *max = end + 1;
            o.chair_gap_max = std::strtod(max, &end);
            if (end == max || *end || !(o.chair_gap_min >= 0 && o.chair_gap_min <= o.chair_gap_max &&
                                        o.chair_gap_max <= 0.6))
                usage_error("--chair-gap needs 0 <= MIN <= MAX <= 0.60 (metres), not '%s'", optarg);
            break;
        }
        case kMaxPoints: o.max_points = static_cast<uint64_t>(integer(optarg, "--max-points", 1000, 100000000)); break;
        case 'q': o.quiet = true; break;
        case 'h': std::fputs(kUsage, stdout); return 0;
        default: usage_error("%s", "bad option"); // getopt printed which
        }
    }
    if (optind < argc)
        usage_error("unexpected argument '%s'", argv[optind]);
    if (o.camera_frame && o.single_view < 0)
        usage_error("%s", "--camera-frame needs --single-view K");
    if ((o.single_view >= 0 || o.camera_frame) && bench_dir)
        usage_error("%s", "--single-view and --camera-frame make one room (--out), not a benchmark set");
    if (!out_dir == !bench_dir)
        usage_error("%s", "give exactly one of --out DIR and --benchmark DIR");

    if (out_dir) {
        Counts counts;
        if (!make_dir(out_dir) || !one_room(o, o.kind, o.seed, out_dir, counts))
            return 1;
        return 0;
    }

    if (!make_dir(bench_dir))
        return 1;
    Counts total;
    int rooms = 0;
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < AFM_ROOM_KIND_COUNT; ++k)
        for (long s = 0; s < count; ++s) {
            char name[64];
            std::snprintf(name, sizeof name, "/%s-%02ld", afm_room_kind_name(k), s);
            const std::string dir = std::string(bench_dir) + name;
            Counts one;
            if (!make_dir(dir) || !one_room(o, static_cast<afm_room_kind_t>(k), static_cast<uint64_t>(s), dir, one))
                return 1;
            for (int i = 0; i < 3; ++i) {
                total.pos[i] += one.pos[i];
                total.all[i] += one.all[i];
            }
            ++rooms;
        }
    std::printf("Class imbalance over %d synthetic rooms (afm-synth --benchmark, %ld per kind)\n", rooms, count);
    std::printf("%-18s %12s %14s %16s\n", "Affordance", "# Positive", "# Negative", "Imbalance ratio");
    for (int i = 0; i < 3; ++i) {
        const uint64_t neg = total.all[i] - total.pos[i];
        std::printf("%-18s %12" PRIu64 " %14" PRIu64 " %16s\n", kAffordances[i], total.pos[i], neg,
                    ratio(total.pos[i], neg).c_str());
    }
    if (!o.quiet)
        std::fprintf(stderr, "afm-synth: %d rooms in %.1f s\n", rooms, seconds_since(t0));
    return 0;
}
