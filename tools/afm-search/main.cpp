// afm-search: active object search on a scan (thesis chapter 6) — where a
// robot should stand and look to see an object people use (eq. 6.1-6.4),
// the best viewpoints, a tour from the robot that visits them, and a
// picture like Figs. 6.5-6.7.
#include "../common/plan_common.h"

#include <getopt.h>

using namespace afmtool;

namespace {

const char kUsage[] =
    "usage: afm-search --model MODEL --start X,Y [options] SCAN\n"
    "       afm-search --map DIR --start X,Y [options] SCAN\n"
    "\n"
    "Finds where a robot at X,Y should look for an object that people use\n"
    "(thesis chapter 6): the viewpoint likelihood of eq. 6.4 from the skeleton\n"
    "map of the affordance, over the free floor the robot can reach; the best\n"
    "viewpoints (non-maximum suppression); and a tour from the start that visits\n"
    "them along A* paths. Prints the viewpoints in tour order and writes into\n"
    "the output directory:\n"
    "  search.png        top view, viewpoint likelihood, skeletons, viewpoints\n"
    "                    numbered in tour order with their headings, the tour\n"
    "  viewpoints.json   the viewpoints, the tour and its path (docs/formats.md)\n"
    "Coordinates are metres in the scan's frame (docs/planning.md).\n"
    "\n"
    "the affordance map (one of):\n"
    "  -m, --model FILE        infer the map of SCAN with this model\n"
    "      --map DIR           read the map afm-map wrote into DIR (skeletons.json);\n"
    "                          SCAN still gives the obstacles; --model is not read\n"
    "      --scan FILE         the scan, instead of the SCAN argument\n"
    "the search:\n"
    "  -s, --start X,Y         where the robot starts (required)\n"
    "      --object NAME       what to look for: its view model (default monitor)\n"
    "  -a, --affordance NAME   whose skeletons use it (default sitting-working)\n"
    "      --poses SOURCE      the poses eq. 6.4 sums over: 'skeletons' (the\n"
    "                          skeleton map, default), 'positives' (every pose\n"
    "                          above the model's threshold) or 'likelihood' (every\n"
    "                          cell of the likelihood layer with P >= --min-probability\n"
    "                          at its best pose); the last two need --model\n"
    "      --min-probability P the likelihood source's least P (default 0: P > 0)\n"
    "      --robot-radius M    grow obstacles by this, metres (default 0.3)\n"
    "  -n, --max-viewpoints N  most viewpoints (default 20)\n"
    "      --radius M          least distance between viewpoints (default 1.0)\n"
    "      --min-relative F    leave out cells below F x the best (default 0.05)\n"
    "output:\n"
    "  -o, --out DIR           output directory, created if missing (default .)\n"
    "      --ppv N             picture pixels per voxel (default 6)\n"
    "  -r, --resolution M      voxel edge in metres (default 0.10, as afm-map)\n"
    "      --floor Z           floor height in metres, instead of estimating it\n"
    "  -j, --threads N         threads for inference (default: every core)\n"
    "  -q, --quiet             no progress lines (the results are still printed)\n"
    "  -h, --help              show this help\n"
    "\n"
    "exit status: 0 on success, 1 when an input cannot be used (an unreadable\n"
    "scan, model or map directory, an unknown affordance, a start outside the\n"
    "map or in an obstacle), 2 on bad usage (an unknown object too).\n";

// The free cells reachable from start, as an obstacle grid (0 free, 1
// blocked), by 4-connectivity — the planner's, since it never cuts corners.
void reachable(const afm_grid_t &g, const double start[2], GridOwner *out, size_t *n) {
    if (afm_grid_create(&out->g, g.nx, g.ny, g.resolution, g.origin_x, g.origin_y, 1.0f) != AFM_OK)
        die("reachable floor");
    int ix, iy;
    afm_grid_cell_of(&g, start[0], start[1], &ix, &iy);
    std::vector<size_t> q{size_t(iy) * size_t(g.nx) + size_t(ix)};
    out->g.cells[q[0]] = 0.0f;
    for (size_t k = 0; k < q.size(); ++k) {
        const int x = int(q[k] % size_t(g.nx)), y = int(q[k] / size_t(g.nx));
        const int nb[4][2] = {{x - 1, y}, {x + 1, y}, {x, y - 1}, {x, y + 1}};
        for (const auto &p : nb) {
            if (p[0] < 0 || p[1] < 0 || p[0] >= g.nx || p[1] >= g.ny)
                continue;
            const size_t j = size_t(p[1]) * size_t(g.nx) + size_t(p[0]);
            if (out->g.cells[j] != 0.0f && is_free(g, j)) {
                out->g.cells[j] = 0.0f;
                q.push_back(j);
            }
        }
    }
    *n = q.size();
}

double degrees(double rad) { return rad * 180.0 / M_PI; }

} // namespace

int main(int argc, char **argv) {
    afm_tools::program = "afm-search";
    const char *model_path = nullptr, *map_dir = nullptr, *scan_opt = nullptr, *out_dir = ".";
    const char *object = "monitor";
    std::string affordance = "sitting-working";
    bool quiet = false, have_start = false;
    double start[2] = {0, 0}, radius = 0.3;
    int threads = 0;
    afm_scene_params_t sp;
    afm_scene_params_default(&sp);
    afm_render_params_t rp;
    afm_render_params_default(&rp);
    afm_viewpoint_params_t vpp;
    afm_viewpoint_params_default(&vpp);
    enum { kMap = 256, kScan, kObject, kRadius, kSuppress, kMinRel, kPpv, kFloor, kPoses, kMinP };
    int source = AFM_SEARCH_POSES_SKELETONS;
    double min_probability = 0;
    static const option opts[] = {{"model", required_argument, nullptr, 'm'},
                                  {"map", required_argument, nullptr, kMap},
                                  {"scan", required_argument, nullptr, kScan},
                                  {"start", required_argument, nullptr, 's'},
                                  {"object", required_argument, nullptr, kObject},
                                  {"affordance", required_argument, nullptr, 'a'},
                                  {"poses", required_argument, nullptr, kPoses},
                                  {"min-probability", required_argument, nullptr, kMinP},
                                  {"robot-radius", required_argument, nullptr, kRadius},
                                  {"max-viewpoints", required_argument, nullptr, 'n'},
                                  {"radius", required_argument, nullptr, kSuppress},
                                  {"min-relative", required_argument, nullptr, kMinRel},
                                  {"out", required_argument, nullptr, 'o'},
                                  {"ppv", required_argument, nullptr, kPpv},
                                  {"resolution", required_argument, nullptr, 'r'},
                                  {"floor", required_argument, nullptr, kFloor},
                                  {"threads", required_argument, nullptr, 'j'},
                                  {"quiet", no_argument, nullptr, 'q'},
                                  {"help", no_argument, nullptr, 'h'},
                                  {nullptr, 0, nullptr, 0}};
    int c;
    while ((c = getopt_long(argc, argv, "m:s:a:n:o:r:j:qh", opts, nullptr)) != -1) {
        switch (c) {
        case 'm': model_path = optarg; break;
        case kMap: map_dir = optarg; break;
        case kPoses:
            if (std::strcmp(optarg, "skeletons") == 0)
                source = AFM_SEARCH_POSES_SKELETONS;
            else if (std::strcmp(optarg, "positives") == 0)
                source = AFM_SEARCH_POSES_POSITIVES;
            else if (std::strcmp(optarg, "likelihood") == 0)
                source = AFM_SEARCH_POSES_LIKELIHOOD;
            else
                usage_error(std::string("--poses is 'skeletons', 'positives' or 'likelihood', got '") + optarg + "'");
            break;
        case kMinP:
            min_probability = number(optarg, "--min-probability");
            if (!(min_probability >= 0 && min_probability <= 1))
                usage_error("--min-probability must be in [0, 1]");
            break;
        case kScan: scan_opt = optarg; break;
        case 's': parse_point(optarg, "--start", start), have_start = true; break;
        case kObject: object = optarg; break;
        case 'a': affordance = optarg; break;
        case kRadius:
            radius = number(optarg, "--robot-radius");
            if (radius < 0 || radius > 10)
                usage_error("--robot-radius must be in [0, 10] metres");
            break;
        case 'n': {
            const double v = number(optarg, "--max-viewpoints");
            if (v < 1 || v > 100000 || v != std::floor(v))
                usage_error("--max-viewpoints must be a whole number from 1 to 100000");
            vpp.max_count = size_t(v);
            break;
        }
        case kSuppress:
            vpp.radius = number(optarg, "--radius");
            if (vpp.radius < 0 || vpp.radius > 1000)
                usage_error("--radius must be in [0, 1000] metres");
            break;
        case kMinRel:
            vpp.min_relative = number(optarg, "--min-relative");
            if (vpp.min_relative < 0 || vpp.min_relative > 1)
                usage_error("--min-relative must be in [0, 1]");
            break;
        case 'o': out_dir = optarg; break;
        case kPpv: rp.pixels_per_voxel = int(number(optarg, "--ppv")); break;
        case 'r': sp.resolution = number(optarg, "--resolution"); break;
        case kFloor: sp.floor_z = number(optarg, "--floor"); break;
        case 'j': threads = int(number(optarg, "--threads")); break;
        case 'q': quiet = true; break;
        case 'h': std::fputs(kUsage, stdout); return 0;
        default: usage_error("unknown option");
        }
    }
    const int positional = argc - optind;
    if (positional > 1 || (positional == 1 && scan_opt))
        usage_error("give one scan, as SCAN or --scan");
    const char *scan_path = positional == 1 ? argv[optind] : scan_opt;
    if (!scan_path)
        usage_error("give the scan (SCAN or --scan)");
    if (!model_path && !map_dir)
        usage_error("give --model (infer the map) or --map (afm-map's output)");
    if (!have_start)
        usage_error("--start is required");
    if (map_dir && source != AFM_SEARCH_POSES_SKELETONS)
        usage_error("--poses positives and likelihood need --model: afm-map's directory holds the skeleton map only");
    if (rp.pixels_per_voxel < 1 || rp.pixels_per_voxel > 64)
        usage_error("--ppv must be in [1, 64]");
    afm_search_params_t sparams;
    if (afm_search_params_for_object(object, &sparams) != AFM_OK)
        usage_error(std::string("no view model for the object '") + object + "' (known: monitor)");
    auto say = [&](const std::string &s) {
        if (!quiet) {
            std::fputs(s.c_str(), stdout);
            std::fflush(stdout);
        }
    };

    Scene scene = load_scene(scan_path, sp, say, nullptr);
    GridOwner raw, obst;
    obstacles(scene.get(), radius, &raw, &obst);
    check_point(raw.g, obst.g, radius, start, "start");
    GridOwner floor;
    size_t nreach = 0;
    reachable(obst.g, start, &floor, &nreach);
    say(fmt("obstacles: %zu of %d cells free for a robot of radius %.2f m, %zu of them reachable from the start\n",
            count_free(obst.g), obst.g.nx * obst.g.ny, radius, nreach));

    MapSource src;
    open_map(map_dir ? nullptr : model_path, map_dir, {affordance}, scene.get(), threads, say, &src);
    const std::vector<afm_map_skeleton_t> sk = src.skeletons(affordance);
    // The poses eq. 6.4 sums over: the skeleton map, or (an inferred map)
    // every positive or every likelihood cell.
    std::vector<afm_map_skeleton_t> poses = sk;
    static const char *const kSourceNames[] = {"skeletons", "positives", "likelihood"};
    if (source != AFM_SEARCH_POSES_SKELETONS) {
        size_t a = 0;
        while (a < afm_map_count(src.map.get()) && affordance != afm_map_name(src.map.get(), a))
            ++a;
        afm_map_skeleton_t *p = nullptr;
        size_t np = 0;
        if (afm_search_poses_from_map(src.map.get(), a, source, min_probability, &p, &np) != AFM_OK)
            die("poses of " + affordance);
        poses.assign(p, p + np);
        std::free(p);
    }
    say(fmt("%zu %s skeletons; eq. 6.4 over %zu poses (%s)\n", sk.size(), affordance.c_str(), poses.size(),
            kSourceNames[source]));

    // Eq. 6.4 over the reachable floor, the viewpoints, the tour.
    GridOwner lik, head;
    if (afm_search_likelihood(poses.data(), poses.size(), &floor.g, &sparams, &lik.g, &head.g) != AFM_OK)
        die("viewpoint likelihood");
    std::vector<afm_viewpoint_t> vp(vpp.max_count);
    size_t nv = 0;
    if (afm_search_viewpoints(&lik.g, &head.g, &vpp, vp.data(), &nv) != AFM_OK)
        die("viewpoints");
    vp.resize(nv);
    Planner planner(afm_planner_create(&floor.g, nullptr));
    if (!planner)
        die("planner");
    std::vector<size_t> order(nv + 1);
    size_t norder = 0;
    double total = 0;
    if (nv > 0 && afm_search_tour(planner.get(), start, vp.data(), nv, 0.0, nullptr, order.data(), &norder, &total) !=
                      AFM_OK)
        die("tour");
    order.resize(norder);
    // The tour along the A* paths between consecutive stops.
    int sx = 0, sy = 0;
    afm_grid_cell_of(&floor.g, start[0], start[1], &sx, &sy);
    std::vector<double> route{centre_x(floor.g, sx), centre_y(floor.g, sy)}; // from the start's cell
    std::vector<double> legs;
    const double *from = start;
    for (size_t k = 0; k < norder; ++k) {
        const double to[2] = {vp[order[k]].x, vp[order[k]].y};
        PathOwner p;
        if (afm_planner_plan(planner.get(), from, to, 0.0, &p.p) != AFM_OK)
            die(fmt("path to viewpoint %zu", k + 1));
        route.insert(route.end(), p.p.xy + 2, p.p.xy + 2 * p.p.n);
        legs.push_back(p.p.length);
        from = &vp[order[k]].x;
    }
    std::vector<afm_viewpoint_t> toured;
    for (size_t k : order)
        toured.push_back(vp[k]);

    float lmax = 0;
    for (size_t i = 0; i < size_t(lik.g.nx) * size_t(lik.g.ny); ++i)
        lmax = std::max(lmax, lik.g.cells[i]);
    if (nv == 0)
        std::printf("no viewpoint: the likelihood is zero on the reachable floor (%zu %s skeletons)\n", sk.size(),
                    affordance.c_str());
    else
        std::printf("%zu viewpoints for a %s, in tour order from (%g, %g):\n", norder, object, start[0], start[1]);
    if (norder > 0)
        std::printf("  %3s %8s %8s %9s %12s %8s\n", "#", "x m", "y m", "heading", "likelihood", "leg m");
    for (size_t k = 0; k < norder; ++k) {
        const afm_viewpoint_t &v = toured[k];
        std::printf("  %3zu %8.2f %8.2f %7.1f deg %12.4g %8.2f\n", k + 1, v.x, v.y, degrees(v.theta), v.value,
                    legs[k]);
    }
    std::printf("tour length %.2f m\n", total);

    make_dir(out_dir);
    const std::string dir(out_dir);
    const std::string tour_label = fmt("tour, %.2f m", total);
    afm_render_line_t line{route.data(), route.size() / 2, {0, 110, 230}, 2, tour_label.c_str()};
    const std::string blocked = fmt("not reachable (r %.2f m)", radius);
    const std::string title =
        fmt("afm-search: %s from %s skeletons; %zu viewpoints", object, affordance.c_str(), norder);
    afm_render_overlay_t ov{};
    ov.title = title.c_str();
    ov.blocked = &floor.g;
    ov.blocked_label = blocked.c_str();
    ov.heat = &lik.g;
    ov.heat_lo = 0;
    ov.heat_hi = lmax > 0 ? std::ceil(lmax * 100) / 100 : 1; // a round top for the colour bar
    ov.heat_label = "likelihood, m^-2 rad^-1";
    ov.lines = norder ? &line : nullptr;
    ov.n_lines = norder ? 1 : 0;
    ov.skeletons = sk.data();
    ov.n_skeletons = sk.size();
    ov.skeleton_affordance = affordance.c_str();
    ov.viewpoints = toured.data();
    ov.n_viewpoints = toured.size();
    ov.start = start;
    const std::string png = dir + "/search.png";
    if (afm_render_plan_png(scene.get(), &ov, &rp, png.c_str()) != AFM_OK)
        die(png);

    std::string j = "{\"format\": \"afm-viewpoints 1\", \"frame\": \"map\",\n";
    j += " \"scan\": " + jstr(scan_path) + ",\n";
    j += std::string(" \"map\": ") +
         (map_dir ? "{\"dir\": " + jstr(map_dir) + "}" : "{\"model\": " + jstr(model_path) + "}") + ",\n";
    j += " \"grid\": " + jgrid(floor.g) + ", \"robot_radius\": " + jnum(radius) + ",\n";
    j += " \"object\": " + jstr(object) + ", \"affordance\": " + jstr(affordance) +
         fmt(", \"skeletons\": %zu, \"poses\": {\"source\": \"%s\", \"n\": %zu}, \"max_likelihood\": ", sk.size(),
             kSourceNames[source], poses.size()) +
         jnum(lmax) + ",\n";
    j += " \"start\": [" + jcoord(start[0]) + ", " + jcoord(start[1]) + "], \"tour_length\": " + jnum(total) + ",\n";
    j += " \"viewpoints\": [";
    for (size_t k = 0; k < norder; ++k) {
        const afm_viewpoint_t &v = toured[k];
        j += fmt("%s\n  {\"order\": %zu, \"x\": %s, \"y\": %s, \"theta\": %s, \"likelihood\": %s, \"leg\": %s}",
                 k ? "," : "", k + 1, jcoord(v.x).c_str(), jcoord(v.y).c_str(), jnum(v.theta).c_str(),
                 jnum(v.value).c_str(), jnum(legs[k]).c_str());
    }
    j += norder ? "],\n" : "],\n";
    j += " \"path\": " + jpoints(route.data(), route.size() / 2) + "}\n";
    const std::string json = dir + "/viewpoints.json";
    write_text(json, j);
    say(fmt("wrote %s, %s\n", png.c_str(), json.c_str()));
    return 0;
}
