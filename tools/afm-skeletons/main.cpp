// afm-skeletons: derives afm's built-in skeleton templates from CAD-60 the
// way the thesis did (§3.2.7.1): recorded skeletons of people sitting on a
// couch, working at a computer and working standing, clustered with k-means
// (k = 3), one representative pose per cluster. docs/skeletons.md tells the
// whole story and the numbers found.
#include "afm/body.h"
#include "cad60.h"
#include "frame.h"
#include "../common/cli.h"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <utility>
#include <stdexcept>
#include <string>
#include <vector>

using afm_tools::usage_error;
using afm_tools::die;
using afm_tools::number;

namespace {

const char kUsage[] =
    "usage: afm-skeletons [options]\n"
    "\n"
    "Derives skeleton templates from the CAD-60 recordings: every frame of\n"
    "a09/a10 (couch), a16 (computer) and a03/a11/a12 (whiteboard, cooking)\n"
    "is levelled, normalised and clustered with k-means; each cluster is named\n"
    "after its majority activity group and represented by its member nearest\n"
    "the centroid. Progress and the summary go to stderr.\n"
    "\n"
    "options:\n"
    "  --data DIR     CAD-60 folder (default ../shared/data/cad60, from the\n"
    "                 current directory, i.e. run it from the repository root)\n"
    "  --out FILE     write the templates to FILE (format: docs/skeletons.md)\n"
    "  --k N          number of clusters (default 3)\n"
    "  --seed N       first k-means++ seed (default 1)\n"
    "  --restarts N   run k-means from seeds N..N+restarts-1 and keep the\n"
    "                 partition of least squared distance (default 10)\n"
    "  --raw          also use the person1_raw_*.txt whole recordings\n"
    "  --pitch DEG    camera pitch to assume (positive: looking up) instead of\n"
    "                 measuring it from the standing people\n"
    "  --print-c      print the C table for lib/src/body/builtin_templates.cpp\n"
    "                 on stdout\n"
    "  --check        compare the result with the library's built-in templates;\n"
    "                 exit 0 if they are identical, 1 if not\n"
    "  --help         print this and exit\n";

struct Options {
    std::string data = "../shared/data/cad60";
    std::string out;
    int k = 3;
    uint64_t seed = 1;
    int restarts = 10;
    bool raw = false;
    bool have_pitch = false;
    double pitch_deg = 0;
    bool print_c = false;
    bool check = false;
};

template <typename T> T parse_number(const char *flag, const char *s) {
    T v{};
    auto r = std::from_chars(s, s + std::strlen(s), v);
    if (r.ec != std::errc() || *r.ptr != '\0')
        usage_error(std::string(flag) + ": '" + s + "' is not a valid number");
    return v;
}

Options parse_options(int argc, char **argv) {
    Options o;
    for (int i = 1; i < argc; ++i) {
        std::string a = argv[i];
        auto value = [&]() -> const char * {
            if (i + 1 >= argc)
                usage_error(a + " needs a value");
            return argv[++i];
        };
        if (a == "--help" || a == "-h") {
            std::fputs(kUsage, stdout);
            std::exit(0);
        } else if (a == "--data") {
            o.data = value();
        } else if (a == "--out") {
            o.out = value();
        } else if (a == "--k") {
            o.k = parse_number<int>("--k", value());
            if (o.k < 1)
                usage_error("--k must be at least 1");
        } else if (a == "--seed") {
            o.seed = parse_number<uint64_t>("--seed", value());
        } else if (a == "--restarts") {
            o.restarts = parse_number<int>("--restarts", value());
            if (o.restarts < 1)
                usage_error("--restarts must be at least 1");
        } else if (a == "--raw") {
            o.raw = true;
        } else if (a == "--pitch") {
            const char *s = value();
            char *end = nullptr;
            o.pitch_deg = std::strtod(s, &end);
            if (end == s || *end != '\0' || !std::isfinite(o.pitch_deg) || std::fabs(o.pitch_deg) >= 80)
                usage_error(std::string("--pitch: '") + s + "' is not an angle in degrees in (-80, 80)");
            o.have_pitch = true;
        } else if (a == "--print-c") {
            o.print_c = true;
        } else if (a == "--check") {
            o.check = true;
        } else {
            usage_error("unknown option '" + a + "'");
        }
    }
    return o;
}

const double kDeg = 180.0 / 3.14159265358979323846;

// One normalised frame and where it came from.
struct Sample {
    size_t rec, frame;
};

double dist2(const afm_skeleton_t &a, const afm_skeleton_t &b) {
    double d = (static_cast<double>(a.torso_height) - b.torso_height) * (static_cast<double>(a.torso_height) - b.torso_height);
    for (int j = 0; j < AFM_JOINT_COUNT; ++j)
        for (int c = 0; c < 3; ++c) {
            double e = static_cast<double>(a.joints[j][c]) - b.joints[j][c];
            d += e * e;
        }
    return d;
}

// A float as a C++ literal that reads back to the same value.
std::string c_float(float v) {
    char buf[64];
    auto r = std::to_chars(buf, buf + sizeof buf, v);
    std::string s(buf, r.ptr);
    if (s.find_first_of(".e") == std::string::npos)
        s += ".0";
    return s + "f";
}

std::string command_line(const Options &o) {
    // The data's location is not part of the result (the comment names the
    // recordings), so the table reads the same wherever the data was.
    std::string s = "build/bin/afm-skeletons";
    if (o.k != 3)
        s += " --k " + std::to_string(o.k);
    if (o.seed != 1)
        s += " --seed " + std::to_string(o.seed);
    if (o.restarts != 10)
        s += " --restarts " + std::to_string(o.restarts);
    if (o.raw)
        s += " --raw";
    if (o.have_pitch)
        s += " --pitch " + std::to_string(o.pitch_deg);
    return s + " --print-c";
}

// The recordings of --data (and --raw), with a line on what was read.
std::vector<cad60::Recording> read_recordings(const Options &o) {
    std::vector<cad60::Recording> recs = cad60::read_dir(o.data, o.raw);
    size_t frames = 0, dropped = 0;
    for (const auto &r : recs) {
        frames += r.frames.size();
        dropped += static_cast<size_t>(r.dropped);
    }
    std::fprintf(stderr, "afm-skeletons: read %zu recordings from %s: %zu frames (%zu untracked frames left out)\n",
                 recs.size(), o.data.c_str(), frames, dropped);
    return recs;
}

// 1. The vertical (see frame.h): from the sideways tilt of every standing
// frame pooled, and per session to show the spread; or --pitch. lv: the
// frames of each recording, levelled by frame::level.
frame::Up find_up(const Options &o, const std::vector<cad60::Recording> &recs,
                  const std::vector<std::vector<frame::World>> &lv) {
    std::vector<frame::World> standing;
    for (size_t i = 0; i < recs.size(); ++i)
        if (recs[i].group == cad60::STANDING_WORKING)
            standing.insert(standing.end(), lv[i].begin(), lv[i].end());
    frame::Up up;
    if (o.have_pitch) {
        up.a = std::tan(o.pitch_deg / kDeg);
        std::fprintf(stderr, "afm-skeletons: camera pitch %.2f deg (given), roll 0\n", o.pitch_deg);
        return up;
    }
    up = frame::estimate_up(standing);
    std::fprintf(stderr,
                 "afm-skeletons: camera pitch %+.2f deg (positive: looking up), roll %+.2f deg, from the sideways "
                 "tilt of %zu standing frames (observability: pitch %.0f, roll %.0f frame-equivalents)\n",
                 std::atan(up.a) * kDeg, std::atan(up.b) * kDeg, standing.size(), up.observed_a, up.observed_b);
    // Per session (activity and person): the camera was set up anew for each.
    std::map<std::pair<std::string, int>, std::vector<frame::World>> sessions;
    for (size_t i = 0; i < recs.size(); ++i)
        if (recs[i].group == cad60::STANDING_WORKING) {
            auto &s = sessions[{recs[i].activity, recs[i].person}];
            s.insert(s.end(), lv[i].begin(), lv[i].end());
        }
    double lo = 1e9, hi = -1e9;
    for (const auto &s : sessions) {
        frame::Up u = frame::estimate_up(s.second);
        double p = std::atan(u.a) * kDeg, r = std::atan(u.b) * kDeg;
        lo = std::min(lo, p);
        hi = std::max(hi, p);
        std::fprintf(stderr, "afm-skeletons:   session %s p%d: pitch %+.1f deg, roll %+.1f deg\n",
                     s.first.first.c_str(), s.first.second, p, r);
    }
    if (lo <= hi)
        std::fprintf(stderr, "afm-skeletons: per-session pitch ranges from %+.1f to %+.1f deg\n", lo, hi);
    return up;
}

// Every usable frame, normalised, and where each came from.
struct Frames {
    std::vector<afm_skeleton_t> templ;
    std::vector<Sample> from;
};

// 2. Floor per segment file (per 30 frames of a raw recording), then
// normalise every frame (afm_skeleton_normalize: torso at the origin,
// facing +x, left +y). Throws when fewer than k frames are usable.
Frames normalise(const Options &o, const std::vector<cad60::Recording> &recs,
                 const std::vector<std::vector<frame::World>> &lv, const frame::Leveller &leveller) {
    Frames out;
    size_t unusable = 0;
    for (size_t i = 0; i < recs.size(); ++i) {
        std::vector<frame::World> w;
        for (const auto &f : lv[i])
            w.push_back(leveller.apply(f));
        const size_t block = std::max<size_t>(1, recs[i].floor_block);
        for (size_t b = 0; b < w.size(); b += block) {
            size_t e = std::min(w.size(), b + block);
            std::vector<float> feet;
            for (size_t f = b; f < e; ++f)
                feet.push_back(std::min(w[f].p[AFM_JOINT_LEFT_FOOT][2], w[f].p[AFM_JOINT_RIGHT_FOOT][2]));
            float floor = static_cast<float>(frame::floor_z(feet));
            for (size_t f = b; f < e; ++f) {
                afm_skeleton_t t;
                if (afm_skeleton_normalize(w[f].p, floor, cad60::group_name(recs[i].group), &t) != AFM_OK) {
                    ++unusable;
                    continue;
                }
                out.templ.push_back(t);
                out.from.push_back({i, f});
            }
        }
    }
    if (unusable)
        std::fprintf(stderr, "afm-skeletons: %zu frames without a heading left out\n", unusable);
    if (out.templ.size() < static_cast<size_t>(o.k))
        throw std::runtime_error("only " + std::to_string(out.templ.size()) + " usable frames for k = " +
                                 std::to_string(o.k));
    return out;
}

// The partition k-means kept: centroids, and each frame's cluster.
struct Clusters {
    std::vector<afm_skeleton_t> cent;
    std::vector<int> assign;
};

// 3. k-means (§3.2.7.1), restarted from several seeds, keeping the
// partition of least within-cluster squared distance (the k-means
// objective): one k-means++ start can stop in a poor local minimum.
Clusters cluster(const Options &o, const std::vector<afm_skeleton_t> &templ) {
    Clusters out;
    out.cent.resize(static_cast<size_t>(o.k));
    out.assign.resize(templ.size());
    std::vector<afm_skeleton_t> c2(out.cent.size());
    std::vector<int> a2(templ.size());
    double best_sse = -1;
    uint64_t best_seed = o.seed;
    for (int r = 0; r < o.restarts; ++r) {
        uint64_t seed = o.seed + static_cast<uint64_t>(r);
        if (afm_skeleton_kmeans(templ.data(), templ.size(), o.k, seed, c2.data(), a2.data()) != AFM_OK)
            throw std::runtime_error(std::string("k-means failed: ") + afm_error_detail());
        double sse = 0;
        for (size_t i = 0; i < templ.size(); ++i)
            sse += dist2(templ[i], c2[static_cast<size_t>(a2[i])]);
        std::fprintf(stderr, "afm-skeletons: k-means seed %llu: mean squared distance to centroid %.5f m^2\n",
                     static_cast<unsigned long long>(seed), sse / static_cast<double>(templ.size()));
        if (best_sse < 0 || sse < best_sse) {
            best_sse = sse;
            best_seed = seed;
            out.cent = c2;
            out.assign = a2;
        }
    }
    std::fprintf(stderr, "afm-skeletons: kept seed %llu\n", static_cast<unsigned long long>(best_seed));
    return out;
}

// For comparison: the k-means objective of the partition by activity group.
void report_group_partition(const std::vector<cad60::Recording> &recs, const Frames &fr) {
    const std::vector<afm_skeleton_t> &templ = fr.templ;
    std::vector<afm_skeleton_t> g(cad60::GROUP_COUNT);
    std::vector<double> acc(cad60::GROUP_COUNT * 46, 0.0);
    std::vector<size_t> cnt(cad60::GROUP_COUNT, 0);
    for (size_t i = 0; i < templ.size(); ++i) {
        size_t gi = static_cast<size_t>(recs[fr.from[i].rec].group);
        ++cnt[gi];
        for (int j = 0; j < AFM_JOINT_COUNT; ++j)
            for (int c = 0; c < 3; ++c)
                acc[gi * 46 + static_cast<size_t>(j * 3 + c)] += templ[i].joints[j][c];
        acc[gi * 46 + 45] += templ[i].torso_height;
    }
    double sse = 0;
    for (size_t gi = 0; gi < g.size(); ++gi) {
        for (int j = 0; j < AFM_JOINT_COUNT; ++j)
            for (int c = 0; c < 3; ++c)
                g[gi].joints[j][c] = cnt[gi] ? static_cast<float>(acc[gi * 46 + static_cast<size_t>(j * 3 + c)] / static_cast<double>(cnt[gi])) : 0.0f;
        g[gi].torso_height = cnt[gi] ? static_cast<float>(acc[gi * 46 + 45] / static_cast<double>(cnt[gi])) : 0.0f;
    }
    for (size_t i = 0; i < templ.size(); ++i)
        sse += dist2(templ[i], g[static_cast<size_t>(recs[fr.from[i].rec].group)]);
    std::fprintf(stderr, "afm-skeletons: (partition by activity group: %.5f m^2)\n",
                 sse / static_cast<double>(templ.size()));
}

// Each cluster's frames per activity group, its size, the group it is
// named after, and how many frames fall in their cluster's majority group.
struct Naming {
    std::vector<std::vector<size_t>> count; // [cluster][group]
    std::vector<size_t> size;
    std::vector<int> group_of;
    size_t majority_total = 0;
};

// 4. Name the clusters after activity groups. With k = 3 the names are
// the one-to-one assignment of the three groups that puts the most frames
// in a cluster of their own group's name (a plain majority vote can give
// two clusters one name); otherwise each cluster takes its majority
// group, numbered when repeated.
Naming name_clusters(const std::vector<cad60::Recording> &recs, const Frames &fr, const Clusters &cl) {
    const std::vector<int> &assign = cl.assign;
    const size_t K = cl.cent.size(), G = cad60::GROUP_COUNT;
    Naming out;
    std::vector<std::vector<size_t>> &count = out.count;
    count.assign(K, std::vector<size_t>(G, 0));
    out.size.assign(K, 0);
    for (size_t i = 0; i < fr.templ.size(); ++i) {
        ++count[static_cast<size_t>(assign[i])][static_cast<size_t>(recs[fr.from[i].rec].group)];
        ++out.size[static_cast<size_t>(assign[i])];
    }
    std::vector<int> &group_of = out.group_of;
    group_of.resize(K);
    for (size_t m = 0; m < K; ++m) {
        group_of[m] = static_cast<int>(std::max_element(count[m].begin(), count[m].end()) - count[m].begin());
        out.majority_total += count[m][static_cast<size_t>(group_of[m])];
    }
    if (K == G) {
        std::vector<int> perm = {0, 1, 2};
        size_t best_match = 0;
        do {
            size_t match = 0;
            for (size_t m = 0; m < K; ++m)
                match += count[m][static_cast<size_t>(perm[m])];
            if (match > best_match) {
                best_match = match;
                group_of = perm;
            }
        } while (std::next_permutation(perm.begin(), perm.end()));
        for (size_t m = 0; m < K; ++m)
            if (count[m][static_cast<size_t>(group_of[m])] == 0)
                std::fprintf(stderr, "afm-skeletons: warning: cluster %zu is named %s but holds none of its frames: "
                                     "the clusters do not follow the activity groups (try more --restarts)\n",
                             m, cad60::group_name(group_of[m]));
        std::fprintf(stderr, "afm-skeletons: %zu of %zu frames (%.3f) fall in the cluster named after their group\n",
                     best_match, fr.templ.size(), static_cast<double>(best_match) / static_cast<double>(fr.templ.size()));
    }
    return out;
}

// The template of a cluster is one recorded frame: of the cluster's
// members from the group it is named after, the one nearest their mean.
// A recorded pose, not an average (an average of differing poses can be
// one nobody takes, with shortened limbs); the densest part of the
// cluster, which is what "the most frequently seen pose in each cluster"
// (§3.2.7.1) asks for; and of the named activity even when the cluster
// also holds similar poses of another (see docs/skeletons.md). In cluster
// order, named, each reported.
std::vector<afm_skeleton_t> pick_templates(const std::vector<cad60::Recording> &recs, const Frames &fr,
                                           const Clusters &cl, const Naming &nm) {
    const std::vector<afm_skeleton_t> &templ = fr.templ;
    const std::vector<Sample> &from = fr.from;
    const std::vector<int> &assign = cl.assign;
    const std::vector<std::vector<size_t>> &count = nm.count;
    std::vector<afm_skeleton_t> result;
    std::vector<std::string> used;
    for (size_t m = 0; m < cl.cent.size(); ++m) {
        const int g = nm.group_of[m];
        auto member = [&](size_t i) {
            return assign[i] == static_cast<int>(m) && (count[m][static_cast<size_t>(g)] == 0 || recs[from[i].rec].group == g);
        };
        double acc[46] = {0};
        size_t n = 0;
        for (size_t i = 0; i < templ.size(); ++i) {
            if (!member(i))
                continue;
            ++n;
            for (int j = 0; j < AFM_JOINT_COUNT; ++j)
                for (int c = 0; c < 3; ++c)
                    acc[j * 3 + c] += templ[i].joints[j][c];
            acc[45] += templ[i].torso_height;
        }
        afm_skeleton_t mean{};
        for (int j = 0; j < AFM_JOINT_COUNT; ++j)
            for (int c = 0; c < 3; ++c)
                mean.joints[j][c] = static_cast<float>(acc[j * 3 + c] / static_cast<double>(n));
        mean.torso_height = static_cast<float>(acc[45] / static_cast<double>(n));
        size_t best = templ.size();
        double bd = 0;
        for (size_t i = 0; i < templ.size(); ++i) {
            if (!member(i))
                continue;
            double d = dist2(templ[i], mean);
            if (best == templ.size() || d < bd) {
                bd = d;
                best = i;
            }
        }
        std::string name = cad60::group_name(g);
        for (int k = 2; std::find(used.begin(), used.end(), name) != used.end(); ++k)
            name = std::string(cad60::group_name(g)) + "-" + std::to_string(k);
        used.push_back(name);
        afm_skeleton_t t = templ[best];
        std::snprintf(t.name, sizeof t.name, "%s", name.c_str());
        result.push_back(t);
        const auto &src = recs[from[best].rec];
        std::fprintf(stderr,
                     "afm-skeletons: cluster %zu '%s': %zu frames (sitting-relaxing %zu, sitting-working %zu, "
                     "standing-working %zu), purity %.3f; mean torso height %.3f m\n",
                     m, name.c_str(), nm.size[m], count[m][0], count[m][1], count[m][2],
                     static_cast<double>(*std::max_element(count[m].begin(), count[m].end())) /
                         static_cast<double>(nm.size[m]),
                     static_cast<double>(cl.cent[m].torso_height));
        std::fprintf(stderr,
                     "afm-skeletons:   template: %s frame %zu, %.3f m from the mean of the cluster's %zu %s frames; "
                     "torso %.3f m above the floor\n",
                     src.path.c_str(), from[best].frame, std::sqrt(bd), n, cad60::group_name(g),
                     static_cast<double>(t.torso_height));
    }
    return result;
}

// Which activities each cluster holds, for docs/skeletons.md, and the
// clusters' purity.
void report_activities(const std::vector<cad60::Recording> &recs, const Frames &fr, const Clusters &cl,
                       const Naming &nm) {
    const size_t K = cl.cent.size();
    std::map<std::string, std::vector<size_t>> by_activity;
    for (size_t i = 0; i < fr.templ.size(); ++i) {
        auto &v = by_activity[recs[fr.from[i].rec].activity];
        v.resize(K, 0);
        ++v[static_cast<size_t>(cl.assign[i])];
    }
    for (const auto &a : by_activity) {
        std::string line;
        for (size_t m = 0; m < K; ++m)
            line += " " + std::to_string(a.second[m]);
        std::fprintf(stderr, "afm-skeletons:   %s frames per cluster:%s\n", a.first.c_str(), line.c_str());
    }
    std::fprintf(stderr, "afm-skeletons: purity %.3f (%zu of %zu frames in their cluster's majority group)\n",
                 static_cast<double>(nm.majority_total) / static_cast<double>(fr.templ.size()), nm.majority_total,
                 fr.templ.size());
}

// --print-c: the templates as the C table of lib/src/body/builtin_templates.cpp.
void print_c_table(const Options &o, size_t recordings, size_t frames, const std::vector<afm_skeleton_t> &result) {
    std::printf("// Made by `%s` (run from the repository root) from the CAD-60\n"
                "// recordings in ../shared/data/cad60 (%zu recordings, %zu frames clustered); see\n"
                "// docs/skeletons.md.\n",
                command_line(o).c_str(), recordings, frames);
    std::printf("static const afm_skeleton_t kBuiltin[] = {\n");
    for (const auto &t : result) {
        std::printf("    {\"%s\",\n     %s,\n     {\n", t.name, c_float(t.torso_height).c_str());
        for (int j = 0; j < AFM_JOINT_COUNT; ++j)
            std::printf("         {%s, %s, %s}, // %s\n", c_float(t.joints[j][0]).c_str(),
                        c_float(t.joints[j][1]).c_str(), c_float(t.joints[j][2]).c_str(), afm_joint_name(j));
        std::printf("     }},\n");
    }
    std::printf("};\n");
}

// --check: whether the templates equal the library's built-in ones.
bool same_as_builtin(const std::vector<afm_skeleton_t> &result) {
    bool same = afm_skeleton_builtin_count() == static_cast<int>(result.size());
    if (!same)
        std::fprintf(stderr, "afm-skeletons: check: %d built-in templates, %zu derived\n",
                     afm_skeleton_builtin_count(), result.size());
    for (const auto &t : result) {
        afm_skeleton_t b;
        if (afm_skeleton_builtin_by_name(t.name, &b) != AFM_OK) {
            std::fprintf(stderr, "afm-skeletons: check: no built-in template '%s'\n", t.name);
            same = false;
            continue;
        }
        double worst = std::fabs(static_cast<double>(b.torso_height) - t.torso_height);
        for (int j = 0; j < AFM_JOINT_COUNT; ++j)
            for (int c = 0; c < 3; ++c)
                worst = std::max(worst, std::fabs(static_cast<double>(b.joints[j][c]) - t.joints[j][c]));
        if (worst != 0) {
            std::fprintf(stderr, "afm-skeletons: check: '%s' differs from the built-in by up to %.3g m\n",
                         t.name, worst);
            same = false;
        }
    }
    std::fprintf(stderr, "afm-skeletons: check: %s\n",
                 same ? "the derived templates equal the built-in ones" : "MISMATCH with the built-in templates");
    return same;
}

int run(const Options &o) {
    const std::vector<cad60::Recording> recs = read_recordings(o);
    std::vector<std::vector<frame::World>> lv(recs.size()); // every frame, levelled
    for (size_t i = 0; i < recs.size(); ++i)
        for (const auto &f : recs[i].frames)
            lv[i].push_back(frame::level(f));
    const frame::Leveller leveller(find_up(o, recs, lv));
    const Frames fr = normalise(o, recs, lv, leveller);
    const Clusters cl = cluster(o, fr.templ);
    report_group_partition(recs, fr);
    const Naming nm = name_clusters(recs, fr, cl);
    std::vector<afm_skeleton_t> result = pick_templates(recs, fr, cl, nm);
    report_activities(recs, fr, cl, nm);
    std::sort(result.begin(), result.end(),
              [](const afm_skeleton_t &a, const afm_skeleton_t &b) { return std::strcmp(a.name, b.name) < 0; });

    // 5. Outputs.
    if (!o.out.empty()) {
        if (afm_skeleton_save(o.out.c_str(), result.data(), static_cast<int>(result.size())) != AFM_OK)
            throw std::runtime_error(afm_error_detail());
        std::fprintf(stderr, "afm-skeletons: wrote %zu templates to %s\n", result.size(), o.out.c_str());
    }
    if (o.print_c)
        print_c_table(o, recs.size(), fr.templ.size(), result);
    if (o.check)
        return same_as_builtin(result) ? 0 : 1;
    return 0;
}

} // namespace

int main(int argc, char **argv) {
    afm_tools::program = "afm-skeletons";
    Options o = parse_options(argc, argv);
    try {
        return run(o);
    } catch (const std::exception &e) {
        std::fprintf(stderr, "afm-skeletons: error: %s\n", e.what());
        return 1;
    }
}
