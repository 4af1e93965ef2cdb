// What afm-plan and afm-search share: usage and input errors, parsing X,Y,
// the scan's scene, the affordance map of a model or of an afm-map
// directory, the obstacle grid, checking a start or goal against it, and
// small JSON output helpers.
#ifndef AFM_TOOLS_COMMON_PLAN_COMMON_H
#define AFM_TOOLS_COMMON_PLAN_COMMON_H

#include "afm/afm.h"
#include "cli.h"

#include <dirent.h>

#include <algorithm>
#include <cerrno>
#include <cstdarg>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace afmtool {

using afm_tools::number;
using afm_tools::usage_error;

// An input that cannot be used: exit 1 with the message as given.
[[noreturn]] inline void input_error(const std::string &msg) { afm_tools::die(msg); }

// A failed afm call: exit 1 naming what, with the library's detail.
[[noreturn]] inline void die(const std::string &what) { afm_tools::die_detail(what); }

inline void parse_point(const char *s, const char *flag, double xy[2]) {
    char extra;
    if (std::sscanf(s, "%lf,%lf%c", &xy[0], &xy[1], &extra) != 2 || !std::isfinite(xy[0]) || !std::isfinite(xy[1]))
        usage_error(std::string(flag) + " needs X,Y in metres, got '" + s + "'");
}

// --reading: 'line' or 'cell', as AFM_PLAN_COST_LINE or _CELL.
inline int parse_reading(const char *s, const char *flag) {
    if (std::strcmp(s, "line") == 0)
        return AFM_PLAN_COST_LINE;
    if (std::strcmp(s, "cell") == 0)
        return AFM_PLAN_COST_CELL;
    usage_error(std::string(flag) + " is 'line' or 'cell', got '" + s + "'");
}

inline std::string fmt(const char *f, ...) __attribute__((format(printf, 1, 2)));
inline std::string fmt(const char *f, ...) {
    va_list ap, copy;
    va_start(ap, f);
    va_copy(copy, ap);
    const int n = std::vsnprintf(nullptr, 0, f, copy);
    va_end(copy);
    std::string out(n > 0 ? size_t(n) : 0, '\0');
    if (n > 0)
        std::vsnprintf(&out[0], size_t(n) + 1, f, ap);
    va_end(ap);
    return out;
}

struct Clock {
    std::chrono::steady_clock::time_point t0 = std::chrono::steady_clock::now();
    double ms() {
        const auto t = std::chrono::steady_clock::now();
        const double d = std::chrono::duration<double, std::milli>(t - t0).count();
        t0 = t;
        return d;
    }
};

struct GridOwner {
    afm_grid_t g{};
    GridOwner() = default;
    GridOwner(const GridOwner &) = delete;
    GridOwner &operator=(const GridOwner &) = delete;
    ~GridOwner() { afm_grid_free(&g); }
};
struct PathOwner {
    afm_path_t p{};
    PathOwner() = default;
    PathOwner(const PathOwner &) = delete;
    PathOwner &operator=(const PathOwner &) = delete;
    ~PathOwner() { afm_path_free(&p); }
};
template <typename T, void (*F)(T *)> struct Deleter {
    void operator()(T *p) const { F(p); }
};
using Cloud = std::unique_ptr<afm_cloud_t, Deleter<afm_cloud_t, afm_cloud_destroy>>;
using Scene = std::unique_ptr<afm_scene_t, Deleter<afm_scene_t, afm_scene_destroy>>;
using Model = std::unique_ptr<afm_model_t, Deleter<afm_model_t, afm_model_destroy>>;
using Map = std::unique_ptr<afm_map_t, Deleter<afm_map_t, afm_map_destroy>>;
using Planner = std::unique_ptr<afm_planner_t, Deleter<afm_planner_t, afm_planner_destroy>>;

inline bool is_free(const afm_grid_t &g, size_t i) {
    const float v = g.cells[i];
    return std::isfinite(v) && v >= 0.0f && v < 0.5f;
}
inline double centre_x(const afm_grid_t &g, int ix) { return g.origin_x + (ix + 0.5) * g.resolution; }
inline double centre_y(const afm_grid_t &g, int iy) { return g.origin_y + (iy + 0.5) * g.resolution; }

// Where the affordance map comes from and what the tools read of it: per
// affordance, the likelihood grid and the skeleton map.
struct MapSource {
    Model model;
    Map map;            // --model: inferred
    std::string dir;    // --map: afm-map's output
    std::string origin; // for messages: the model or the directory

    // The affordances there are, for "unknown affordance" messages.
    std::vector<std::string> names() const {
        std::vector<std::string> out;
        if (map) {
            for (size_t a = 0; a < afm_map_count(map.get()); ++a)
                out.push_back(afm_map_name(map.get(), a));
            return out;
        }
        if (DIR *d = opendir(dir.c_str())) {
            while (const dirent *e = readdir(d)) {
                const std::string n = e->d_name;
                if (n.size() > 5 && n.compare(n.size() - 5, 5, ".grid") == 0)
                    out.push_back(n.substr(0, n.size() - 5));
            }
            closedir(d);
        }
        std::sort(out.begin(), out.end());
        return out;
    }

    [[noreturn]] void unknown(const std::string &name) const {
        std::string have;
        for (const std::string &n : names())
            have += (have.empty() ? "" : ", ") + n;
        input_error(fmt("%s: no affordance '%s' (it has: %s)", origin.c_str(), name.c_str(),
                        have.empty() ? "none" : have.c_str()));
    }

    // The likelihood grid of affordance name into *out (a copy, owned).
    void likelihood(const std::string &name, GridOwner *out) const {
        if (map) {
            size_t a = 0;
            while (a < afm_map_count(map.get()) && name != afm_map_name(map.get(), a))
                ++a;
            if (a == afm_map_count(map.get()))
                unknown(name);
            afm_grid_t view;
            if (afm_map_layer(map.get(), a, AFM_MAP_LIKELIHOOD, &view) != AFM_OK ||
                afm_grid_create(&out->g, view.nx, view.ny, view.resolution, view.origin_x, view.origin_y, 0.0f) !=
                    AFM_OK)
                die("likelihood of " + name);
            std::copy(view.cells, view.cells + size_t(view.nx) * size_t(view.ny), out->g.cells);
            return;
        }
        const std::string path = dir + "/" + name + ".grid";
        if (!std::filesystem::exists(path))
            unknown(name);
        char got[64];
        afm_grid_t layers[AFM_MAP_LAYER_COUNT] = {};
        if (afm_map_grid_load(path.c_str(), got, layers) != AFM_OK)
            die(path);
        out->g = layers[AFM_MAP_LIKELIHOOD];
        for (int k = 0; k < AFM_MAP_LAYER_COUNT; ++k)
            if (k != AFM_MAP_LIKELIHOOD)
                afm_grid_free(&layers[k]);
    }

    // The skeleton map of affordance name.
    std::vector<afm_map_skeleton_t> skeletons(const std::string &name) const {
        if (map) {
            size_t a = 0;
            while (a < afm_map_count(map.get()) && name != afm_map_name(map.get(), a))
                ++a;
            if (a == afm_map_count(map.get()))
                unknown(name);
            const afm_map_skeleton_t *s = nullptr;
            size_t n = 0;
            if (afm_map_skeletons(map.get(), a, &s, &n) != AFM_OK)
                die("skeletons of " + name);
            return std::vector<afm_map_skeleton_t>(s, s + n);
        }
        const std::string path = dir + "/skeletons.json";
        afm_map_skeleton_t *s = nullptr;
        size_t n = 0;
        const int rc = afm_map_skeletons_load(path.c_str(), name.c_str(), &s, &n);
        if (rc == AFM_ENOTFOUND)
            unknown(name);
        if (rc != AFM_OK)
            die(path);
        std::vector<afm_map_skeleton_t> out(s, s + n);
        std::free(s);
        return out;
    }
};

// The scene of a scan, with progress lines through say.
template <typename Say> Scene load_scene(const char *scan, const afm_scene_params_t &sp, Say say, Cloud *keep) {
    Clock clock;
    afm_cloud_t *cloud = nullptr;
    if (afm_cloud_load(scan, AFM_FORMAT_AUTO, nullptr, &cloud) != AFM_OK)
        die(scan);
    Cloud c(cloud);
    Scene scene(afm_scene_create(cloud, &sp));
    if (!scene)
        die(scan);
    afm_scene_info_t info;
    afm_scene_info(scene.get(), &info);
    say(fmt("loaded %s: %zu points, %d x %d voxels of %.2f m, floor at z = %.3f m, in %.0f ms\n", scan,
            afm_cloud_size(cloud), info.nx, info.ny, info.resolution, info.floor_z, clock.ms()));
    if (keep)
        *keep = std::move(c);
    return scene;
}

// The map: inferred from the model, or read from afm-map's directory (which
// must hold skeletons.json). With a model, the affordances needed are
// checked before the inference, which takes a while.
template <typename Say>
void open_map(const char *model_path, const char *map_dir, const std::vector<std::string> &needed,
              const afm_scene_t *scene, int threads, Say say, MapSource *out) {
    Clock clock;
    if (map_dir) {
        out->dir = map_dir;
        out->origin = map_dir;
        const std::string sk = out->dir + "/skeletons.json";
        std::error_code ec;
        if (!std::filesystem::exists(map_dir, ec))
            input_error(fmt("%s: cannot read the map: no such directory (give afm-map's --out directory)", map_dir));
        if (!std::filesystem::is_directory(map_dir, ec))
            input_error(fmt("%s: cannot read the map: not a directory (give afm-map's --out directory)", map_dir));
        if (std::FILE *f = std::fopen(sk.c_str(), "rb"))
            std::fclose(f);
        else
            input_error(fmt("%s: cannot read the map: %s: %s", map_dir, sk.c_str(), std::strerror(errno)));
        say(fmt("map: %s\n", map_dir));
        return;
    }
    afm_model_t *m = nullptr;
    if (afm_model_load(model_path, &m) != AFM_OK)
        die(model_path);
    out->model.reset(m);
    out->origin = model_path;
    for (const std::string &name : needed)
        if (afm_model_find(m, name.c_str()) < 0) {
            std::string have;
            for (size_t a = 0; a < afm_model_count(m); ++a) {
                afm_model_affordance_t ma;
                if (afm_model_get(m, a, &ma) == AFM_OK)
                    have += (have.empty() ? "" : ", ") + std::string(ma.skeleton.name);
            }
            input_error(fmt("%s: no affordance '%s' (it has: %s)", model_path, name.c_str(),
                            have.empty() ? "none" : have.c_str()));
        }
    afm_map_params_t mp;
    afm_map_params_default(&mp);
    mp.nthreads = threads;
    afm_map_t *map = nullptr;
    if (afm_map_infer(m, scene, nullptr, nullptr, &mp, &map) != AFM_OK)
        die("inference with " + std::string(model_path));
    out->map.reset(map);
    say(fmt("map: inferred with %s (%zu affordances) in %.0f ms\n", model_path, afm_map_count(map), clock.ms()));
}

// The obstacle grid of the scene and its inflation by the robot's radius.
inline void obstacles(const afm_scene_t *scene, double radius, GridOwner *raw, GridOwner *inflated) {
    if (afm_plan_occupancy(scene, nullptr, &raw->g) != AFM_OK)
        die("obstacle grid");
    if (afm_plan_inflate(&raw->g, radius, &inflated->g) != AFM_OK)
        die("inflating the obstacles");
}

inline size_t count_free(const afm_grid_t &g) {
    size_t n = 0;
    for (size_t i = 0; i < size_t(g.nx) * size_t(g.ny); ++i)
        n += is_free(g, i);
    return n;
}

// Exits 1 with a clear message when xy is outside the grid or in a blocked
// cell of the inflated grid (saying why, and the nearest free point).
inline void check_point(const afm_grid_t &raw, const afm_grid_t &inflated, double radius, const double xy[2],
                        const char *what) {
    int ix, iy;
    const afm_grid_t &g = inflated;
    if (afm_grid_cell_of(&g, xy[0], xy[1], &ix, &iy) != AFM_OK)
        input_error(fmt("%s (%g, %g) is outside the map: x in [%.2f, %.2f), y in [%.2f, %.2f) m", what, xy[0], xy[1],
                        g.origin_x, g.origin_x + g.nx * g.resolution, g.origin_y, g.origin_y + g.ny * g.resolution));
    const size_t i = size_t(iy) * size_t(g.nx) + size_t(ix);
    if (is_free(g, i))
        return;
    const std::string why_s = is_free(raw, i) ? fmt("within the robot's radius (%.2f m) of an obstacle", radius)
                                        : std::string("on an obstacle or where the scan saw no floor");
    double best = INFINITY, bx = 0, by = 0;
    for (int y = 0; y < g.ny; ++y)
        for (int x = 0; x < g.nx; ++x)
            if (is_free(g, size_t(y) * size_t(g.nx) + size_t(x))) {
                const double d = std::hypot(centre_x(g, x) - xy[0], centre_y(g, y) - xy[1]);
                if (d < best)
                    best = d, bx = centre_x(g, x), by = centre_y(g, y);
            }
    const std::string hint =
        std::isfinite(best) ? fmt("; the nearest free point is %.2f,%.2f", bx, by) : std::string("; no cell is free");
    input_error(fmt("%s (%g, %g) is in an obstacle: cell (%d, %d) is %s%s", what, xy[0], xy[1], ix, iy,
                    why_s.c_str(), hint.c_str()));
}

// ---- output ----------------------------------------------------------------

inline void make_dir(const std::string &dir) {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec || !std::filesystem::is_directory(dir))
        input_error(fmt("%s: cannot create the output directory: %s", dir.c_str(),
                        ec ? ec.message().c_str() : "not a directory"));
}

// Writes text to path through a temporary file renamed into place.
inline void write_text(const std::string &path, const std::string &text) {
    const std::string tmp = path + ".tmp";
    std::FILE *f = std::fopen(tmp.c_str(), "wb");
    if (!f)
        input_error(fmt("%s: cannot write: %s", path.c_str(), std::strerror(errno)));
    const bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
    if (std::fclose(f) != 0 || !ok || std::rename(tmp.c_str(), path.c_str()) != 0) {
        std::remove(tmp.c_str());
        input_error(fmt("%s: cannot write: %s", path.c_str(), std::strerror(errno)));
    }
}

// A number for JSON: shortest %g form that reads back the same, finite only.
inline std::string jnum(double v) {
    if (!std::isfinite(v))
        return "null";
    char buf[40];
    for (int p = 6; p <= 17; ++p) {
        std::snprintf(buf, sizeof buf, "%.*g", p, v);
        if (std::strtod(buf, nullptr) == v)
            break;
    }
    return buf;
}

inline std::string jstr(const std::string &s) {
    std::string out = "\"";
    for (char c : s) {
        if (c == '"' || c == '\\')
            out += '\\', out += c;
        else if (static_cast<unsigned char>(c) < 0x20)
            out += fmt("\\u%04x", c);
        else
            out += c;
    }
    return out + "\"";
}

// A coordinate in metres, to the micrometre (cell centres read 1.25, not
// 1.2500000000000002).
inline std::string jcoord(double v) { return jnum(std::round(v * 1e6) / 1e6 + 0.0); }

inline std::string jpoints(const double *xy, size_t n) {
    std::string s = "[";
    for (size_t k = 0; k < n; ++k)
        s += (k ? ", [" : "[") + jcoord(xy[2 * k]) + ", " + jcoord(xy[2 * k + 1]) + "]";
    return s + "]";
}

inline std::string jgrid(const afm_grid_t &g) {
    return fmt("{\"nx\": %d, \"ny\": %d, \"resolution\": %s, \"origin\": [%s, %s]}", g.nx, g.ny,
               jnum(g.resolution).c_str(), jcoord(g.origin_x).c_str(), jcoord(g.origin_y).c_str());
}

} // namespace afmtool

#endif
