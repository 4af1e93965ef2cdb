// afm-plan: context-aware path planning on a scan (thesis chapter 7) — the
// shortest path P_S and the Global Path with Minimal Distractions P_A over
// the social cost of the affordance map (eq. 7.1) or a proxemic cost, which
// of the two Alg. 3 follows and why, and pictures like Figs. 7.3–7.6.
#include "../common/plan_common.h"

#include <getopt.h>

using namespace afmtool;

namespace {

const char kUsage[] =
    "usage: afm-plan --model MODEL --start X,Y --goal X,Y [options] SCAN\n"
    "       afm-plan --map DIR --start X,Y --goal X,Y [options] SCAN\n"
    "       afm-plan --free-points[=N] SCAN\n"
    "\n"
    "Plans a path across SCAN (PLY, PCD, OctoMap .bt/.ot) that keeps away from\n"
    "where people would be, by the context-aware strategy of Alg. 3 (thesis\n"
    "§7.4.3): the shortest path P_S, the Global Path with Minimal Distractions\n"
    "P_A (A* on length + w x social cost, eq. 7.2), and which of the two the\n"
    "robot follows. Prints both and writes into the output directory:\n"
    "  plan.png          top view, social cost, the skeleton map, both paths,\n"
    "                    start and goal\n"
    "  social-cost.png   the social cost alone\n"
    "  paths.json        both paths' points, lengths, costs and the choice\n"
    "                    (docs/formats.md)\n"
    "Obstacles come from the scan: every floor cell with something in the\n"
    "robot's height band (0.05-1.5 m) or no floor seen, grown by the robot's\n"
    "radius. Coordinates are metres in the scan's frame (docs/planning.md).\n"
    "\n"
    "the affordance map (one of):\n"
    "  -m, --model FILE        infer the map of SCAN with this model\n"
    "      --map DIR           read the map afm-map wrote into DIR (skeletons.json,\n"
    "                          <affordance>.grid); SCAN still gives the obstacles\n"
    "      --scan FILE         the scan, instead of the SCAN argument\n"
    "the task:\n"
    "  -s, --start X,Y         where the robot starts (required)\n"
    "  -g, --goal X,Y          where it goes (required)\n"
    "      --robot-radius M    grow obstacles by this, metres (default 0.3)\n"
    "      --cost KIND         the social cost g_S: 'affordance' (eq. 7.1, default):\n"
    "                          10 x the likelihood P(a | x) of the affordances;\n"
    "                          'proxemic': a Gaussian round each skeleton of their\n"
    "                          skeleton maps, longer in front (docs/planning.md)\n"
    "  -a, --affordance NAME   whose likelihood or skeletons make the cost; repeat\n"
    "                          for several (default sitting-working)\n"
    "      --combine max|sum   several affordances: max (default) or sum of P\n"
    "      --spread M          give every cell the highest g_S within M metres\n"
    "                          (default 0: none); 1.2, a person's personal space,\n"
    "                          carries eq. 7.1's cost from the chairs to the floor\n"
    "                          round them (docs/planning.md)\n"
    "      --reading R         how eq. 7.2 charges g_S: 'line' (l(1 + w mean g_S)\n"
    "                          per step, default) or 'cell' (l + w g_S(v) per step\n"
    "                          into v; about 1/resolution times stronger)\n"
    "  -w, --weight W          social weight w of P_A (default 1; 0 = shortest)\n"
    "      --path-threshold T  T_p of Alg. 3: follow P_A when it is at most T x 100 %\n"
    "                          longer than P_S (default 0.25)\n"
    "      --free-points[=N]   print N free points (default 6) of the obstacle grid,\n"
    "                          one X,Y a line, spread far apart on the largest\n"
    "                          connected free area (so paths join them), and exit;\n"
    "                          needs no model, prints nothing else\n"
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
    "scan, model or map directory, an unknown affordance, a start or goal\n"
    "outside the map or in an obstacle, no path between them), 2 on bad usage.\n";

// Free points far apart on the largest 4-connected free area (the planner's
// moves never cut corners, so its connectivity is 4-connectivity):
// farthest-point sampling from the cell farthest from the area's centroid.
std::vector<std::pair<double, double>> free_points(const afm_grid_t &g, size_t n) {
    const size_t N = size_t(g.nx) * size_t(g.ny);
    std::vector<int> comp(N, -1);
    std::vector<size_t> best;
    int label = 0;
    for (size_t s = 0; s < N; ++s) {
        if (comp[s] >= 0 || !is_free(g, s))
            continue;
        std::vector<size_t> cells{s};
        comp[s] = label;
        for (size_t k = 0; k < cells.size(); ++k) {
            const int x = int(cells[k] % size_t(g.nx)), y = int(cells[k] / size_t(g.nx));
            const int nb[4][2] = {{x - 1, y}, {x + 1, y}, {x, y - 1}, {x, y + 1}};
            for (const auto &q : nb) {
                if (q[0] < 0 || q[1] < 0 || q[0] >= g.nx || q[1] >= g.ny)
                    continue;
                const size_t j = size_t(q[1]) * size_t(g.nx) + size_t(q[0]);
                if (comp[j] < 0 && is_free(g, j)) {
                    comp[j] = label;
                    cells.push_back(j);
                }
            }
        }
        if (cells.size() > best.size())
            best.swap(cells);
        ++label;
    }
    std::vector<std::pair<double, double>> out;
    if (best.empty())
        return out;
    auto xy = [&](size_t i) {
        return std::pair<double, double>(centre_x(g, int(i % size_t(g.nx))), centre_y(g, int(i / size_t(g.nx))));
    };
    double cx = 0, cy = 0;
    for (size_t i : best) {
        cx += xy(i).first;
        cy += xy(i).second;
    }
    cx /= double(best.size()), cy /= double(best.size());
    std::vector<double> dmin(best.size());
    for (size_t k = 0; k < best.size(); ++k)
        dmin[k] = std::hypot(xy(best[k]).first - cx, xy(best[k]).second - cy);
    while (out.size() < std::min(n, best.size())) {
        const size_t k = size_t(std::max_element(dmin.begin(), dmin.end()) - dmin.begin());
        const auto p = xy(best[k]);
        out.push_back(p);
        if (out.size() == 1)
            std::fill(dmin.begin(), dmin.end(), INFINITY);
        for (size_t j = 0; j < best.size(); ++j)
            dmin[j] = std::min(dmin[j], std::hypot(xy(best[j]).first - p.first, xy(best[j]).second - p.second));
    }
    return out;
}

std::string path_json(const afm_path_t &p) {
    return fmt("{\"length\": %s, \"social\": %s, \"cost\": %s, \"n\": %zu, \"points\": %s}", jnum(p.length).c_str(),
               jnum(p.social).c_str(), jnum(p.cost).c_str(), p.n, jpoints(p.xy, p.n).c_str());
}

} // namespace

int main(int argc, char **argv) {
    afm_tools::program = "afm-plan";
    const char *model_path = nullptr, *map_dir = nullptr, *scan_opt = nullptr, *out_dir = ".";
    bool quiet = false, have_start = false, have_goal = false, proxemic = false;
    long free_count = 0;
    double start[2] = {0, 0}, goal[2] = {0, 0}, radius = 0.3;
    int combine = AFM_PLAN_COMBINE_MAX, threads = 0;
    std::vector<std::string> affordances;
    afm_scene_params_t sp;
    afm_scene_params_default(&sp);
    afm_render_params_t rp;
    afm_render_params_default(&rp);
    afm_navigator_params_t np;
    afm_navigator_params_default(&np);
    enum { kMap = 256, kScan, kRadius, kCost, kCombine, kThreshold, kFree, kPpv, kFloor, kSpread, kReading };
    double spread = 0;
    static const option opts[] = {{"model", required_argument, nullptr, 'm'},
                                  {"map", required_argument, nullptr, kMap},
                                  {"scan", required_argument, nullptr, kScan},
                                  {"start", required_argument, nullptr, 's'},
                                  {"goal", required_argument, nullptr, 'g'},
                                  {"robot-radius", required_argument, nullptr, kRadius},
                                  {"cost", required_argument, nullptr, kCost},
                                  {"spread", required_argument, nullptr, kSpread},
                                  {"reading", required_argument, nullptr, kReading},
                                  {"affordance", required_argument, nullptr, 'a'},
                                  {"combine", required_argument, nullptr, kCombine},
                                  {"weight", required_argument, nullptr, 'w'},
                                  {"path-threshold", required_argument, nullptr, kThreshold},
                                  {"free-points", optional_argument, nullptr, kFree},
                                  {"out", required_argument, nullptr, 'o'},
                                  {"ppv", required_argument, nullptr, kPpv},
                                  {"resolution", required_argument, nullptr, 'r'},
                                  {"floor", required_argument, nullptr, kFloor},
                                  {"threads", required_argument, nullptr, 'j'},
                                  {"quiet", no_argument, nullptr, 'q'},
                                  {"help", no_argument, nullptr, 'h'},
                                  {nullptr, 0, nullptr, 0}};
    int c;
    while ((c = getopt_long(argc, argv, "m:s:g:a:w:o:r:j:qh", opts, nullptr)) != -1) {
        switch (c) {
        case 'm': model_path = optarg; break;
        case kMap: map_dir = optarg; break;
        case kScan: scan_opt = optarg; break;
        case 's': parse_point(optarg, "--start", start), have_start = true; break;
        case 'g': parse_point(optarg, "--goal", goal), have_goal = true; break;
        case kRadius:
            radius = number(optarg, "--robot-radius");
            if (radius < 0 || radius > 10)
                usage_error("--robot-radius must be in [0, 10] metres");
            break;
        case kCost:
            if (std::strcmp(optarg, "affordance") == 0)
                proxemic = false;
            else if (std::strcmp(optarg, "proxemic") == 0)
                proxemic = true;
            else
                usage_error(std::string("--cost is 'affordance' or 'proxemic', got '") + optarg + "'");
            break;
        case kSpread:
            spread = number(optarg, "--spread");
            if (spread < 0 || spread > 100)
                usage_error("--spread must be in [0, 100] metres");
            break;
        case kReading: np.reading = afmtool::parse_reading(optarg, "--reading"); break;
        case 'a': affordances.push_back(optarg); break;
        case kCombine:
            if (std::strcmp(optarg, "max") == 0)
                combine = AFM_PLAN_COMBINE_MAX;
            else if (std::strcmp(optarg, "sum") == 0)
                combine = AFM_PLAN_COMBINE_SUM;
            else
                usage_error(std::string("--combine is 'max' or 'sum', got '") + optarg + "'");
            break;
        case 'w':
            np.w = number(optarg, "--weight");
            if (np.w < 0 || np.w > 1e6)
                usage_error("--weight must be in [0, 1e6]");
            break;
        case kThreshold:
            np.path_threshold = number(optarg, "--path-threshold");
            if (np.path_threshold < 0 || np.path_threshold > 1e6)
                usage_error("--path-threshold must be in [0, 1e6]");
            break;
        case kFree:
            free_count = optarg ? long(number(optarg, "--free-points")) : 6;
            if (free_count < 1 || free_count > 1000)
                usage_error("--free-points takes a count from 1 to 1000");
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
    if (rp.pixels_per_voxel < 1 || rp.pixels_per_voxel > 64)
        usage_error("--ppv must be in [1, 64]");
    if (free_count == 0) {
        if (!model_path && !map_dir)
            usage_error("give --model (infer the map) or --map (afm-map's output)");
        if (model_path && map_dir)
            usage_error("give --model or --map, not both");
        if (!have_start || !have_goal)
            usage_error("--start and --goal are required");
    }
    if (affordances.empty())
        affordances.push_back("sitting-working");
    auto say = [&](const std::string &s) {
        if (!quiet && free_count == 0) {
            std::fputs(s.c_str(), stdout);
            std::fflush(stdout);
        }
    };

    Scene scene = load_scene(scan_path, sp, say, nullptr);
    GridOwner raw, obst;
    obstacles(scene.get(), radius, &raw, &obst);
    if (free_count > 0) {
        const auto pts = free_points(obst.g, size_t(free_count));
        if (pts.empty())
            input_error(fmt("%s: no free cell for a robot of radius %.2f m", scan_path, radius));
        for (const auto &p : pts)
            std::printf("%.2f,%.2f\n", p.first, p.second);
        return 0;
    }
    say(fmt("obstacles: %zu of %d cells free for a robot of radius %.2f m\n", count_free(obst.g), obst.g.nx * obst.g.ny,
            radius));
    check_point(raw.g, obst.g, radius, start, "start");
    check_point(raw.g, obst.g, radius, goal, "goal");

    MapSource src;
    open_map(model_path, map_dir, affordances, scene.get(), threads, say, &src);

    // The social cost on the obstacle grid's geometry.
    GridOwner social;
    std::string names;
    for (const std::string &a : affordances)
        names += (names.empty() ? "" : "+") + a;
    std::string cost_desc;
    // The skeleton maps of the affordances: the proxemic cost's people, and
    // drawn in plan.png either way.
    std::vector<afm_map_skeleton_t> sk;
    for (const std::string &a : affordances) {
        const auto s = src.skeletons(a);
        sk.insert(sk.end(), s.begin(), s.end());
    }
    if (proxemic) {
        if (afm_plan_proxemic_cost(sk.data(), sk.size(), nullptr, &obst.g, &social.g) != AFM_OK)
            die("proxemic cost");
        cost_desc = fmt("proxemic, round %zu %s skeletons", sk.size(), names.c_str());
    } else {
        std::vector<GridOwner> lik(affordances.size());
        std::vector<afm_grid_t> views;
        for (size_t k = 0; k < affordances.size(); ++k) {
            src.likelihood(affordances[k], &lik[k]);
            views.push_back(lik[k].g);
        }
        if (afm_plan_social_cost(views.data(), views.size(), combine, AFM_PLAN_SOCIAL_MAX, &obst.g, &social.g) !=
            AFM_OK)
            die("social cost");
        cost_desc = affordances.size() == 1
                        ? fmt("10 x P(%s)", names.c_str())
                        : fmt("10 x %s P of %s", combine == AFM_PLAN_COMBINE_MAX ? "max" : "sum", names.c_str());
    }
    if (spread > 0) {
        GridOwner spread_cost;
        if (afm_plan_social_spread(&social.g, spread, &spread_cost.g) != AFM_OK)
            die("spread social cost");
        std::swap(social.g, spread_cost.g);
        cost_desc += fmt(", spread over %g m", spread);
    }
    if (np.reading == AFM_PLAN_COST_CELL)
        cost_desc += "; cell reading";
    const size_t ncells = size_t(social.g.nx) * size_t(social.g.ny);
    double peak = 0;
    size_t positive = 0;
    for (size_t i = 0; i < ncells; ++i) {
        peak = std::max(peak, double(social.g.cells[i]));
        positive += social.g.cells[i] > 0;
    }
    say(fmt("social cost: %s; peak %.2f, > 0 on %zu cells\n", cost_desc.c_str(), peak, positive));

    // Alg. 3, lines 1-6.
    std::unique_ptr<afm_navigator_t, Deleter<afm_navigator_t, afm_navigator_destroy>> nav(
        afm_navigator_create(&obst.g, &social.g, &np));
    if (!nav)
        die("navigator");
    int mode = 0;
    PathOwner chosen, ps, pa;
    const int rc = afm_navigator_start(nav.get(), start, goal, &mode, &chosen.p, &ps.p, &pa.p);
    if (rc == AFM_ENOTFOUND)
        input_error(fmt("no path joins start (%g, %g) and goal (%g, %g): they lie in separate free areas (try "
                        "--free-points, or a smaller --robot-radius)",
                        start[0], start[1], goal[0], goal[1]));
    if (rc != AFM_OK)
        die("planning");
    const bool gpmd = mode == AFM_NAV_GPMD;
    const double excess = ps.p.length > 0 ? (pa.p.length - ps.p.length) / ps.p.length : 0.0;
    std::printf("P_S shortest path:     %7.2f m, social cost %8.2f, %zu points\n", ps.p.length, ps.p.social, ps.p.n);
    std::printf("P_A GPMD (w = %g): %*s%7.2f m, social cost %8.2f, %zu points, cost %.2f\n", np.w,
                std::max(0, 6 - int(fmt("%g", np.w).size())), "", pa.p.length, pa.p.social, pa.p.n, pa.p.cost);
    const std::string reason =
        gpmd ? fmt("P_A is %.1f %% longer than P_S, within T_p = %g %%", 100 * excess, 100 * np.path_threshold)
             : fmt("P_A is %.1f %% longer than P_S, beyond T_p = %g %%; on P_S the robot replans on the social "
                   "cost round the people it detects",
                   100 * excess, 100 * np.path_threshold);
    std::printf("Alg. 3 follows %s: %s\n", gpmd ? "P_A (the GPMD)" : "P_S (the shortest path)", reason.c_str());
    if (ps.p.social >= 0.01)
        std::printf("P_A meets %.0f %% of P_S's social cost\n", 100 * pa.p.social / ps.p.social);

    // Pictures and paths.json.
    make_dir(out_dir);
    const std::string dir(out_dir);
    const std::string ls = fmt("P_S shortest, %.2f m%s", ps.p.length, gpmd ? "" : " *");
    const std::string la = fmt("P_A GPMD, %.2f m%s", pa.p.length, gpmd ? " *" : "");
    afm_render_line_t lines[2] = {};
    lines[0] = afm_render_line_t{ps.p.xy, ps.p.n, {0, 150, 255}, 5, ls.c_str()};
    lines[1] = afm_render_line_t{pa.p.xy, pa.p.n, {20, 200, 60}, 2, la.c_str()};
    const std::string blocked = fmt("robot cannot stand (r %.2f m)", radius);
    const std::string title = fmt("afm-plan: P_A %+.0f %% of P_S; Alg. 3 follows %s (*)", 100 * excess,
                                  gpmd ? "P_A" : "P_S");
    afm_render_overlay_t ov{};
    ov.title = title.c_str();
    ov.blocked = &obst.g;
    ov.blocked_label = blocked.c_str();
    ov.heat = &social.g;
    ov.heat_lo = 0;
    ov.heat_hi = AFM_PLAN_SOCIAL_MAX;
    ov.heat_label = "social cost g_S";
    ov.lines = lines;
    ov.n_lines = 2;
    ov.skeletons = sk.data();
    ov.n_skeletons = sk.size();
    ov.skeleton_affordance = names.c_str();
    ov.start = start;
    ov.goal = goal;
    const std::string plan_png = dir + "/plan.png", cost_png = dir + "/social-cost.png";
    if (afm_render_plan_png(scene.get(), &ov, &rp, plan_png.c_str()) != AFM_OK)
        die(plan_png);
    const std::string cost_title = "social cost g_S: " + cost_desc;
    afm_render_overlay_t oc{};
    oc.title = cost_title.c_str();
    oc.blocked = &obst.g;
    oc.blocked_label = blocked.c_str();
    oc.heat = &social.g;
    oc.heat_lo = 0;
    oc.heat_hi = AFM_PLAN_SOCIAL_MAX;
    oc.heat_label = "social cost g_S";
    if (afm_render_plan_png(scene.get(), &oc, &rp, cost_png.c_str()) != AFM_OK)
        die(cost_png);

    std::string aff_list;
    for (const std::string &a : affordances)
        aff_list += (aff_list.empty() ? "" : ", ") + jstr(a);
    std::string j = "{\"format\": \"afm-paths 1\", \"frame\": \"map\",\n";
    j += " \"scan\": " + jstr(scan_path) + ",\n";
    j += std::string(" \"map\": ") + (map_dir ? "{\"dir\": " + jstr(map_dir) + "}" : "{\"model\": " + jstr(model_path) + "}") +
         ",\n";
    j += " \"grid\": " + jgrid(obst.g) + ", \"robot_radius\": " + jnum(radius) + ",\n";
    j += fmt(" \"social_cost\": {\"kind\": \"%s\", \"affordances\": [%s], \"combine\": \"%s\", \"max\": %s, "
             "\"spread\": %s},\n",
             proxemic ? "proxemic" : "affordance", aff_list.c_str(),
             proxemic || combine == AFM_PLAN_COMBINE_MAX ? "max" : "sum", jnum(peak).c_str(), jnum(spread).c_str());
    j += " \"w\": " + jnum(np.w) + ", \"path_threshold\": " + jnum(np.path_threshold) + ", \"reading\": \"" +
         (np.reading == AFM_PLAN_COST_CELL ? "cell" : "line") + "\",\n";
    j += " \"start\": [" + jcoord(start[0]) + ", " + jcoord(start[1]) + "], \"goal\": [" + jcoord(goal[0]) + ", " +
         jcoord(goal[1]) + "],\n";
    j += " \"chosen\": " + jstr(gpmd ? "gpmd" : "shortest") + ", \"excess\": " + jnum(excess) +
         ", \"reason\": " + jstr(reason) + ",\n";
    j += " \"shortest\": " + path_json(ps.p) + ",\n";
    j += " \"gpmd\": " + path_json(pa.p) + "}\n";
    const std::string json = dir + "/paths.json";
    write_text(json, j);
    say(fmt("wrote %s, %s, %s\n", plan_png.c_str(), cost_png.c_str(), json.c_str()));
    return 0;
}
