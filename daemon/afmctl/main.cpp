// afmctl: talk to a running afmd over LCM, and make scan logs for it.
#include "commands.h"
#include "../../tools/common/cli.h"

#include <getopt.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>

using afm_tools::usage_error;
using afm_tools::die;
using afm_tools::integer;
using afm_tools::number;

namespace {

const char kUsage[] =
    "usage: afmctl [options] COMMAND\n"
    "\n"
    "Talks to afmd (daemon/README.md) over LCM, or makes scan logs for it.\n"
    "\n"
    "commands:\n"
    "  status                  print afmd's next status message\n"
    "  wait                    wait until afmd has taken --scans scans and has a map\n"
    "  plan                    ask for a path from --start to --goal; print it\n"
    "  search                  ask for viewpoints to find an object (monitors by\n"
    "                          default) and a tour from --start; print them\n"
    "  burst                   publish --count plan requests from --start to --goal at\n"
    "                          once; exit 0 when each got exactly one reply (OK or\n"
    "                          BUSY), else 1: a load test of afmd's queues\n"
    "  load                    for --seconds, --rate requests a second (plans from\n"
    "                          --start to --goal, searches, human detections);\n"
    "                          print replies, losses and latency percentiles;\n"
    "                          exit 1 when any was lost (scripts/soak.sh)\n"
    "  synth-log               write an LCM log (--out) of the scans a robot walking\n"
    "                          through an afm-synth room would stream, one per\n"
    "                          camera stop, for lcm-logplayer or afmd\n"
    "\n"
    "options:\n"
    "      --url URL           LCM provider (default: LCM's)\n"
    "      --prefix P          channel prefix (default AFM_)\n"
    "      --frame NAME        map frame (default map)\n"
    "  -t, --timeout S         seconds to wait for afmd (default 10)\n"
    "      --scans N           wait: scans to wait for (default 1)\n"
    "      --start X,Y         plan, search: start, metres (search default 0,0)\n"
    "      --goal X,Y          plan: goal, metres\n"
    "      --strategy S        plan: auto (Alg. 3), shortest or gpmd (default auto)\n"
    "  -a, --affordance NAME   plan: affordance to keep away from (repeatable;\n"
    "                          default sitting-working); search: whose skeletons\n"
    "                          hold the object (default sitting-working)\n"
    "  -w, --weight W          plan: social weight w of eq. 7.2 (default afmd's, 1);\n"
    "                          search: weight of the tour's path costs (default 0)\n"
    "      --max-viewpoints N  search: most viewpoints (default 20)\n"
    "      --png FILE          plan, search: draw the answer over the grid\n"
    "      --count N           burst: requests (default 320, 10x afmd's queue)\n"
    "      --seconds S         load: how long (default 60)\n"
    "      --rate R            load: requests a second (default 20)\n"
    "      --kind K            synth-log: office, living, workshop, kitchen (default office)\n"
    "      --seed N            synth-log: room seed (default 7)\n"
    "      --stops N           synth-log: at most N scans (default every stop)\n"
    "      --period S          synth-log: seconds between scans (default 0.5)\n"
    "      --size M            synth-log: room side in metres, 3 to 10 (default: drawn)\n"
    "      --voxel M           synth-log: thin each scan to a point per voxel of M\n"
    "                          metres (default 0.05, afmd's OctoMap resolution)\n"
    "  -o, --out FILE          synth-log: the log to write\n"
    "  -q, --quiet             print less\n"
    "  -h, --help              show this help\n"
    "\n"
    "exit status: 0 on success, 1 when afmd refuses or does not answer, 2 on bad usage.\n";

void point(const char *s, const char *flag, double out[2]) {
    char extra;
    if (std::sscanf(s, "%lf,%lf%c", &out[0], &out[1], &extra) != 2 || !std::isfinite(out[0]) || !std::isfinite(out[1]))
        usage_error(std::string(flag) + " needs X,Y, got '" + s + "'");
}

} // namespace

int main(int argc, char **argv) {
    afm_tools::program = "afmctl";
    afmctl::Options o;
    enum { kUrl = 256, kPrefix, kFrame, kScans, kStart, kGoal, kStrategy, kMaxVp, kPng, kKind, kSeed, kStops, kPeriod, kVoxel, kSize, kCount, kSeconds, kRate };
    static const option opts[] = {{"url", required_argument, nullptr, kUrl},
                                  {"prefix", required_argument, nullptr, kPrefix},
                                  {"frame", required_argument, nullptr, kFrame},
                                  {"timeout", required_argument, nullptr, 't'},
                                  {"scans", required_argument, nullptr, kScans},
                                  {"start", required_argument, nullptr, kStart},
                                  {"goal", required_argument, nullptr, kGoal},
                                  {"strategy", required_argument, nullptr, kStrategy},
                                  {"affordance", required_argument, nullptr, 'a'},
                                  {"weight", required_argument, nullptr, 'w'},
                                  {"max-viewpoints", required_argument, nullptr, kMaxVp},
                                  {"png", required_argument, nullptr, kPng},
                                  {"kind", required_argument, nullptr, kKind},
                                  {"seed", required_argument, nullptr, kSeed},
                                  {"stops", required_argument, nullptr, kStops},
                                  {"period", required_argument, nullptr, kPeriod},
                                  {"voxel", required_argument, nullptr, kVoxel},
                                  {"size", required_argument, nullptr, kSize},
                                  {"count", required_argument, nullptr, kCount},
                                  {"seconds", required_argument, nullptr, kSeconds},
                                  {"rate", required_argument, nullptr, kRate},
                                  {"out", required_argument, nullptr, 'o'},
                                  {"quiet", no_argument, nullptr, 'q'},
                                  {"help", no_argument, nullptr, 'h'},
                                  {nullptr, 0, nullptr, 0}};
    int c;
    while ((c = getopt_long(argc, argv, "t:a:w:o:qh", opts, nullptr)) != -1) {
        switch (c) {
        case kUrl: o.url = optarg; break;
        case kPrefix: o.prefix = optarg; break;
        case kFrame: o.frame = optarg; break;
        case 't': o.timeout = number(optarg, "--timeout"); break;
        case kScans: o.scans = static_cast<int64_t>(number(optarg, "--scans")); break;
        case kStart: point(optarg, "--start", o.start); o.have_start = true; break;
        case kGoal: point(optarg, "--goal", o.goal); o.have_goal = true; break;
        case kStrategy:
            o.strategy = optarg;
            if (o.strategy != "auto" && o.strategy != "shortest" && o.strategy != "gpmd")
                usage_error("--strategy is auto, shortest or gpmd");
            break;
        case 'a': o.affordances.push_back(optarg); break;
        case 'w': o.w = number(optarg, "--weight"); break;
        case kMaxVp: o.max_viewpoints = static_cast<int>(number(optarg, "--max-viewpoints")); break;
        case kPng: o.png = optarg; break;
        case kKind: o.kind = optarg; break;
        case kSeed: o.seed = static_cast<uint64_t>(number(optarg, "--seed")); break;
        case kStops: o.max_stops = static_cast<int>(number(optarg, "--stops")); break;
        case kPeriod: o.period = number(optarg, "--period"); break;
        case kVoxel: o.voxel = number(optarg, "--voxel"); break;
        case kSize: o.size = number(optarg, "--size"); break;
        case kCount: o.count = static_cast<int>(integer(optarg, "--count", 1, 1000000)); break;
        case kSeconds:
            o.seconds = number(optarg, "--seconds");
            if (!(o.seconds > 0))
                usage_error("--seconds must be positive");
            break;
        case kRate:
            o.rate = number(optarg, "--rate");
            if (!(o.rate > 0 && o.rate <= 10000))
                usage_error("--rate is in (0, 10000] requests a second");
            break;
        case 'o': o.out = optarg; break;
        case 'q': o.quiet = true; break;
        case 'h': std::fputs(kUsage, stdout); return 0;
        default: usage_error("unknown option");
        }
    }
    if (optind != argc - 1)
        usage_error("give one COMMAND");
    const std::string cmd = argv[optind];
    try {
        if (cmd == "status") return afmctl::status(o);
        if (cmd == "wait") return afmctl::wait(o);
        if (cmd == "plan") return afmctl::plan(o);
        if (cmd == "search") return afmctl::search(o);
        if (cmd == "burst") return afmctl::burst(o);
        if (cmd == "load") return afmctl::load(o);
        if (cmd == "synth-log") {
            if (o.out.empty())
                usage_error("synth-log needs --out FILE");
            return afmctl::synth_log(o);
        }
    } catch (const std::exception &e) {
        std::fprintf(stderr, "afmctl: %s\n", e.what());
        return 1;
    }
    usage_error("unknown command '" + cmd + "'");
}
