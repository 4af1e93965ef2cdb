// afm-sim: the two applications of the affordance map, simulated in
// synthetic offices — context-aware path planning (thesis §7.5, Alg. 3) and
// active object search for monitors (§6.2.2, Table 6.1).
#include "sim.h"

#include "afm/search.h"

#include "../common/cli.h"

#include <getopt.h>

#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

using afm_tools::die_detail;
using afm_tools::number;
using afm_tools::usage_error;
using namespace afm_sim;

namespace {

const char kUsage[] =
    "usage: afm-sim nav|search [options]\n"
    "\n"
    "Builds synthetic offices (afm/synth.h), scans them, infers their affordance\n"
    "map with MODEL, and simulates one application of the map in each:\n"
    "\n"
    "  nav     context-aware path planning (thesis §7.5). People sit at a share of\n"
    "          the predicted sitting-working skeletons; random tasks (start and goal\n"
    "          at least 3 m apart) are planned by: the shortest path; the GPMD on\n"
    "          the affordance cost of eq. 7.1, and on it spread over the personal\n"
    "          space (1.2 m); the GPMD on a proxemic cost around the predicted\n"
    "          skeletons (ROS social_navigation_layers); and Alg. 3 run among the\n"
    "          people with a detector (cost raised around the robot, as the\n"
    "          thesis, or around the person seen). Prints the path length\n"
    "          against the shortest, length and time inside personal space (1.2 m)\n"
    "          and the least distance to a person.\n"
    "  search  active object search for monitors (§6.2.2): viewpoints from eq. 6.4\n"
    "          summed over each pose source of --poses, each against as many views\n"
    "          covering the free floor evenly; prints the analogue of Table 6.1\n"
    "          (monitors, snaps, snaps with a monitor, monitors seen, tour length).\n"
    "\n"
    "options:\n"
    "  -m, --model FILE      the model (default data/models/default.afm)\n"
    "      --seeds A:B       office seeds A..B-1 (default 0:4)\n"
    "      --affordance NAME the affordance of people at desks (default sitting-working)\n"
    "      --radius M        robot radius, metres (default 0.25)\n"
    "      --people WHERE    nav: where people sit: 'predicted' skeletons (default) or\n"
    "                        the office 'chairs' at desks (the truth the map predicts)\n"
    "      --occupancy F     nav: share of those places with a person (default 0.5)\n"
    "      --tasks N         nav: tasks per office (default 12)\n"
    "      --threshold T     nav: T_p of Alg. 3 (default: the navigator's, %TP%)\n"
    "      --range M         nav: the detector's range, metres (default 3)\n"
    "      --reading R       nav: how eq. 7.2 charges g_S in the GPMD and Alg. 3:\n"
    "                        'line' (l(1 + w mean g_S) per step, g_S per metre) or\n"
    "                        'cell' (l + w g_S(v) per step into v, g_S per cell)\n"
    "                        (default: the navigator's, %READING%)\n"
    "      --weight W        nav: w of the GPMD and Alg. 3 (default: the navigator's, %W%)\n"
    "      --sweep           nav: also the GPMD at every w of --sweep-w in both readings\n"
    "                        on eq. 7.1's cost, on it spread, on the proxemic cost and\n"
    "                        on an oracle of the people's personal space, and Alg. 3\n"
    "                        on the first three at every T_p of --sweep-tp\n"
    "      --sweep-w LIST    nav: the sweep's w, comma-separated (default\n"
    "                        0.01,0.03,0.1,0.3,1,3,10,30)\n"
    "      --sweep-tp LIST   nav: the sweep's T_p (default 0,0.05,0.1,0.15,0.25,0.5)\n"
    "      --picture FILE    nav: draw the paths of one task of the first office\n"
    "                        (PNG): of those with both ends outside everyone's\n"
    "                        personal space, the one whose shortest path spends\n"
    "                        the most inside it\n"
    "      --poses LIST      search: the poses eq. 6.4 sums over, comma-separated:\n"
    "                        'skeletons' (the skeleton map, one pose per 0.5 m),\n"
    "                        'positives' (every pose above the model's threshold),\n"
    "                        'likelihood' (every cell of the likelihood layer with\n"
    "                        P >= --min-probability, at its best pose)\n"
    "                        (default skeletons,positives,likelihood)\n"
    "      --min-probability P\n"
    "                        search: the likelihood source's least P (default 0:\n"
    "                        every cell with P > 0)\n"
    "  -j, --threads N       threads for the map (default: every core)\n"
    "  -q, --quiet           print only the summary\n"
    "  -h, --help            show this help\n"
    "\n"
    "exit status: 0 on success, 1 when an input cannot be used, 2 on bad usage.\n";

// The usage, with the navigator's defaults filled in.
void print_usage(const afm_navigator_params_t &np) {
    std::string u = kUsage;
    auto put = [&](const char *key, const std::string &v) {
        const size_t at = u.find(key);
        if (at != std::string::npos)
            u.replace(at, std::strlen(key), v);
    };
    char b[32];
    std::snprintf(b, sizeof b, "%g", np.path_threshold);
    put("%TP%", b);
    std::snprintf(b, sizeof b, "%g", np.w);
    put("%W%", b);
    put("%READING%", np.reading == AFM_PLAN_COST_CELL ? "cell" : "line");
    std::fputs(u.c_str(), stdout);
}

// A comma-separated list of numbers, at least one.
std::vector<double> number_list(const char *s, const char *option) {
    std::vector<double> out;
    std::string item;
    for (const char *p = s;; ++p) {
        if (*p == ',' || *p == '\0') {
            if (item.empty())
                usage_error(std::string(option) + ": expected numbers separated by commas, got '" + s + "'");
            out.push_back(number(item.c_str(), option));
            item.clear();
            if (*p == '\0')
                break;
        } else {
            item += *p;
        }
    }
    return out;
}

// --poses: a comma-separated list of pose sources, at least one.
std::vector<int> source_list(const char *s) {
    std::vector<int> out;
    std::string item;
    for (const char *p = s;; ++p) {
        if (*p == ',' || *p == '\0') {
            if (item == "skeletons")
                out.push_back(AFM_SEARCH_POSES_SKELETONS);
            else if (item == "positives")
                out.push_back(AFM_SEARCH_POSES_POSITIVES);
            else if (item == "likelihood")
                out.push_back(AFM_SEARCH_POSES_LIKELIHOOD);
            else
                usage_error("--poses: expected skeletons, positives or likelihood separated by commas, got '%s'", s);
            item.clear();
            if (*p == '\0')
                break;
        } else {
            item += *p;
        }
    }
    return out;
}

} // namespace

int main(int argc, char **argv) {
    afm_tools::program = "afm-sim";
    Options o;
    afm_navigator_params_t np;
    afm_navigator_params_default(&np);
    o.reading = np.reading;
    o.weight = np.w;
    o.threshold = np.path_threshold;
    o.sweep_w = {0.01, 0.03, 0.1, 0.3, 1, 3, 10, 30};
    o.sweep_tp = {0, 0.05, 0.1, 0.15, 0.25, 0.5};
    o.sources = {AFM_SEARCH_POSES_SKELETONS, AFM_SEARCH_POSES_POSITIVES, AFM_SEARCH_POSES_LIKELIHOOD};
    static const option longs[] = {{"model", required_argument, nullptr, 'm'},
                                   {"seeds", required_argument, nullptr, 1},
                                   {"affordance", required_argument, nullptr, 2},
                                   {"radius", required_argument, nullptr, 3},
                                   {"occupancy", required_argument, nullptr, 4},
                                   {"tasks", required_argument, nullptr, 5},
                                   {"threshold", required_argument, nullptr, 6},
                                   {"range", required_argument, nullptr, 7},
                                   {"people", required_argument, nullptr, 8},
                                   {"reading", required_argument, nullptr, 9},
                                   {"weight", required_argument, nullptr, 10},
                                   {"sweep", no_argument, nullptr, 11},
                                   {"sweep-w", required_argument, nullptr, 12},
                                   {"sweep-tp", required_argument, nullptr, 13},
                                   {"picture", required_argument, nullptr, 14},
                                   {"poses", required_argument, nullptr, 15},
                                   {"min-probability", required_argument, nullptr, 16},
                                   {"threads", required_argument, nullptr, 'j'},
                                   {"quiet", no_argument, nullptr, 'q'},
                                   {"help", no_argument, nullptr, 'h'},
                                   {nullptr, 0, nullptr, 0}};
    int c;
    while ((c = getopt_long(argc, argv, "m:j:qh", longs, nullptr)) != -1) {
        switch (c) {
        case 'm': o.model = optarg; break;
        case 1: {
            const char *colon = std::strchr(optarg, ':');
            if (!colon)
                usage_error("--seeds: expected A:B");
            o.seed0 = int(number(std::string(optarg, size_t(colon - optarg)).c_str(), "--seeds"));
            o.seed1 = int(number(colon + 1, "--seeds"));
            if (o.seed0 < 0 || o.seed1 <= o.seed0)
                usage_error("--seeds: expected 0 <= A < B");
            break;
        }
        case 2: o.affordance = optarg; break;
        case 3: o.radius = number(optarg, "--radius"); break;
        case 4: o.occupancy = number(optarg, "--occupancy"); break;
        case 5: o.tasks = int(number(optarg, "--tasks")); break;
        case 6: o.threshold = number(optarg, "--threshold"); break;
        case 7: o.range = number(optarg, "--range"); break;
        case 8:
            o.people = optarg;
            if (o.people != "predicted" && o.people != "chairs")
                usage_error("--people: expected predicted or chairs");
            break;
        case 9: o.reading = afmtool::parse_reading(optarg, "--reading"); break;
        case 10: o.weight = number(optarg, "--weight"); break;
        case 11: o.sweep = true; break;
        case 12: o.sweep_w = number_list(optarg, "--sweep-w"); break;
        case 13: o.sweep_tp = number_list(optarg, "--sweep-tp"); break;
        case 14: o.picture = optarg; break;
        case 15: o.sources = source_list(optarg); break;
        case 16: o.min_probability = number(optarg, "--min-probability"); break;
        case 'j': o.threads = int(number(optarg, "--threads")); break;
        case 'q': o.quiet = true; break;
        case 'h': print_usage(np); return 0;
        default: usage_error("unknown option");
        }
    }
    if (optind + 1 != argc)
        usage_error("expected one mode, nav or search");
    o.mode = argv[optind];
    if (o.mode != "nav" && o.mode != "search")
        usage_error("unknown mode '" + o.mode + "'");
    if (!(o.radius >= 0 && o.radius <= 2) || !(o.occupancy >= 0 && o.occupancy <= 1) || o.tasks < 1)
        usage_error("--radius, --occupancy or --tasks out of range");
    if (!(o.weight >= 0 && o.weight <= 1e6))
        usage_error("--weight: expected a value in [0, 1e6]");
    if (!(o.threshold >= 0 && o.threshold <= 1e6))
        usage_error("--threshold: expected a value in [0, 1e6]");
    if (!(o.min_probability >= 0 && o.min_probability <= 1))
        usage_error("--min-probability: expected a value in [0, 1]");
    for (double w : o.sweep_w)
        if (!(w >= 0 && w <= 1e6))
            usage_error("--sweep-w: every w must lie in [0, 1e6]");
    for (double tp : o.sweep_tp)
        if (!(tp >= 0 && tp <= 1e6))
            usage_error("--sweep-tp: every T_p must lie in [0, 1e6]");
    afm_model_t *model = nullptr;
    if (afm_model_load(o.model.c_str(), &model) != AFM_OK)
        die_detail(o.model);
    std::unique_ptr<afm_model_t, Deleter<afm_model_t, afm_model_destroy>> owner(model);
    if (afm_model_find(model, o.affordance.c_str()) < 0) {
        std::fprintf(stderr, "afm-sim: the model has no affordance '%s'\n", o.affordance.c_str());
        return 1;
    }
    return o.mode == "nav" ? run_nav(o, model) : run_search(o, model);
}
