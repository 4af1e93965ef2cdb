// The map's files (docs/formats.md): skeletons.json, one checksummed binary
// <name>.grid per affordance holding every layer, and a 16-bit PNG of each
// likelihood grid. Every file is written atomically.
#include "map/map_impl.h"

#include "common/checksum.h"
#include "common/internal.h"
#include "common/file_io.h"
#include "image/image.h"

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include <sys/stat.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>

using afm::fail;
using afm::map::Layer;
using nlohmann::json;

namespace {

const char kGridMagic[] = "afm-grid 1";
const char kSkeletonsFormat[] = "afm-skeletons 1";
constexpr size_t kMaxGridCells = size_t{1} << 28;

template <typename T> std::string num(T v) {
    if (!std::isfinite(v))
        return "null";
    char buf[40];
    auto r = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, r.ptr);
}

std::string skeleton_json(const afm_map_skeleton_t &s) {
    return "{\"x\": " + num(s.x) + ", \"y\": " + num(s.y) + ", \"z\": " + num(s.z) + ", \"theta\": " + num(s.theta) +
           ", \"score\": " + num(s.score) + ", \"probability\": " + num(s.probability) +
           ", \"collides\": " + (s.collides ? "true" : "false") + "}";
}

std::string skeletons_body(const afm_map &m) {
    std::string s = "{\"format\": \"" + std::string(kSkeletonsFormat) + "\", \"frame\": \"map\",\n \"nms_radius\": " +
                    num(m.params.nms_radius) + ", \"affordances\": [";
    for (size_t a = 0; a < m.layers.size(); ++a) {
        const Layer &L = m.layers[a];
        s += a ? ",\n" : "\n";
        s += "  {\"name\": " + json(std::string(L.model.skeleton.name)).dump() +
             ", \"threshold\": " + num(L.model.threshold) + ",\n   \"skeletons\": [";
        for (size_t i = 0; i < L.skeletons.size(); ++i)
            s += (i ? ",\n    " : "\n    ") + skeleton_json(L.skeletons[i]);
        s += "],\n   \"positives\": [";
        for (size_t i = 0; i < L.positives.size(); ++i)
            s += (i ? ",\n    " : "\n    ") + skeleton_json(L.positives[i]);
        s += "]}";
    }
    return s + "\n]}\n";
}

void put_le32(std::string &out, float v) {
    uint32_t u;
    std::memcpy(&u, &v, 4);
    for (int i = 0; i < 4; ++i)
        out.push_back(static_cast<char>((u >> (8 * i)) & 0xff));
}

float get_le32(const unsigned char *p) {
    const uint32_t u = p[0] | (p[1] << 8) | (p[2] << 16) | (static_cast<uint32_t>(p[3]) << 24);
    float v;
    std::memcpy(&v, &u, 4);
    return v;
}

std::string grid_file(const afm_map &m, size_t a) {
    const Layer &L = m.layers[a];
    afm_grid_t g;
    afm_map_layer(&m, a, AFM_MAP_LIKELIHOOD, &g);
    std::string meta = "{\"affordance\": " + json(std::string(L.model.skeleton.name)).dump() +
                       ", \"frame\": \"map\", \"nx\": " + std::to_string(g.nx) + ", \"ny\": " + std::to_string(g.ny) +
                       ", \"resolution\": " + num(g.resolution) + ", \"origin\": [" + num(g.origin_x) + ", " +
                       num(g.origin_y) + "], \"layers\": [\"likelihood\", \"score\", \"theta\", \"z\"]" +
                       ", \"encoding\": \"float32le\", \"threshold\": " + num(L.model.threshold) + "}\n";
    std::string body = meta;
    body.reserve(meta.size() + AFM_MAP_LAYER_COUNT * L.layers[0].size() * 4);
    for (const auto &layer : L.layers)
        for (float v : layer)
            put_le32(body, v);
    char head[64];
    std::snprintf(head, sizeof head, "%s\nfnv1a64 %016llx\n", kGridMagic,
                  static_cast<unsigned long long>(afm::fnv1a64(body.data(), body.size())));
    return head + body;
}

// Likelihood 0…1 as 0…65535, +y up like every afm plan picture.
void write_likelihood_png(const afm_map &m, size_t a, const std::string &path) {
    afm_grid_t g;
    afm_map_layer(&m, a, AFM_MAP_LIKELIHOOD, &g);
    cv::Mat img(g.ny, g.nx, CV_16UC1);
    for (int iy = 0; iy < g.ny; ++iy)
        for (int ix = 0; ix < g.nx; ++ix) {
            const double p = std::clamp(static_cast<double>(g.cells[static_cast<size_t>(iy) * g.nx + ix]), 0.0, 1.0);
            img.at<uint16_t>(g.ny - 1 - iy, ix) = static_cast<uint16_t>(std::lround(p * 65535.0));
        }
    afm::image::write_png(img, path);
}

void make_dir(const std::string &dir) {
    if (mkdir(dir.c_str(), 0777) != 0 && errno != EEXIST)
        fail(AFM_EIO, "%s: cannot create directory: %s", dir.c_str(), std::strerror(errno));
    struct stat st;
    if (stat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode))
        fail(AFM_EIO, "%s: not a directory", dir.c_str());
}

// A file-name-safe form of an affordance name (names come from model files).
std::string file_stem(const char *name) {
    std::string s;
    for (const char *p = name; *p; ++p)
        s += (std::isalnum(static_cast<unsigned char>(*p)) || *p == '-' || *p == '_') ? *p : '_';
    return s.empty() ? "affordance" : s;
}

// j[key] when it is a string, else "" (never throws on a wrong type).
std::string text(const json &j, const char *key) {
    return j.is_object() && j.contains(key) && j[key].is_string() ? j[key].get<std::string>() : std::string();
}

double number(const json &j, const char *key, const std::string &file) {
    if (!j.contains(key) || !j[key].is_number())
        fail(AFM_EFORMAT, "%s: \"%s\" is missing or not a number", file.c_str(), key);
    return j[key].get<double>();
}

} // namespace

extern "C" {

int afm_map_save(const afm_map_t *map, const char *dir) {
    return afm::guard([&] {
        if (!map || !dir || !*dir)
            fail(AFM_EINVAL, "afm_map_save: NULL argument");
        const std::string d(dir);
        make_dir(d);
        afm::io::write_file_atomic(d + "/skeletons.json", skeletons_body(*map));
        for (size_t a = 0; a < map->layers.size(); ++a) {
            const std::string stem = d + "/" + file_stem(map->layers[a].model.skeleton.name);
            afm::io::write_file_atomic(stem + ".grid", grid_file(*map, a));
            write_likelihood_png(*map, a, stem + "-likelihood.png");
        }
    });
}

int afm_map_grid_load(const char *path, char name[64], afm_grid_t out[AFM_MAP_LAYER_COUNT]) {
    std::string all;
    int rc = afm::guard([&] {
        if (!path || !name || !out)
            fail(AFM_EINVAL, "afm_map_grid_load: NULL argument");
        all = afm::io::read_file(path);
    });
    return rc != AFM_OK ? rc : afm_map_grid_parse(all.data(), all.size(), path, name, out);
}

int afm_map_grid_parse(const char *bytes, size_t len, const char *path, char name[64],
                       afm_grid_t out[AFM_MAP_LAYER_COUNT]) {
    return afm::guard([&] {
        if (!bytes || !path || !name || !out)
            fail(AFM_EINVAL, "afm_map_grid_parse: NULL argument");
        const std::string file(path);
        const std::string all(bytes, len);
        const size_t l1 = all.find('\n');
        if (l1 == std::string::npos || all.compare(0, l1, kGridMagic) != 0)
            fail(AFM_EFORMAT, "%s: not an afm grid (expected \"%s\" on line 1)", path, kGridMagic);
        const size_t l2 = all.find('\n', l1 + 1);
        if (l2 == std::string::npos)
            fail(AFM_EFORMAT, "%s: truncated header", path);
        char want[64];
        std::snprintf(want, sizeof want, "fnv1a64 %016llx",
                      static_cast<unsigned long long>(afm::fnv1a64(all.data() + l2 + 1, all.size() - l2 - 1)));
        if (all.compare(l1 + 1, l2 - l1 - 1, want) != 0)
            fail(AFM_EFORMAT, "%s: checksum mismatch (corrupt or truncated file)", path);
        const size_t l3 = all.find('\n', l2 + 1);
        if (l3 == std::string::npos)
            fail(AFM_EFORMAT, "%s: no metadata line", path);
        json meta = json::parse(all.begin() + static_cast<long>(l2 + 1), all.begin() + static_cast<long>(l3), nullptr,
                                false);
        if (meta.is_discarded() || !meta.is_object())
            fail(AFM_EFORMAT, "%s: metadata is not a JSON object", path);
        if (!meta.contains("affordance") || !meta["affordance"].is_string())
            fail(AFM_EFORMAT, "%s: \"affordance\" is missing", path);
        if (text(meta, "encoding") != "float32le")
            fail(AFM_EFORMAT, "%s: encoding must be \"float32le\"", path);
        const double nx = number(meta, "nx", file), ny = number(meta, "ny", file);
        const double res = number(meta, "resolution", file);
        if (!meta.contains("origin") || !meta["origin"].is_array() || meta["origin"].size() != 2 ||
            !meta["origin"][0].is_number() || !meta["origin"][1].is_number())
            fail(AFM_EFORMAT, "%s: \"origin\" must be [x, y]", path);
        if (!(nx >= 1 && ny >= 1 && nx * ny <= kMaxGridCells) || nx != std::floor(nx) || ny != std::floor(ny))
            fail(AFM_EFORMAT, "%s: bad grid size %g x %g", path, nx, ny);
        const size_t cells = static_cast<size_t>(nx) * static_cast<size_t>(ny);
        if (all.size() - l3 - 1 != cells * AFM_MAP_LAYER_COUNT * 4)
            fail(AFM_EFORMAT, "%s: %zu bytes of cells, expected %zu", path, all.size() - l3 - 1,
                 cells * AFM_MAP_LAYER_COUNT * 4);
        afm_grid_t g[AFM_MAP_LAYER_COUNT] = {};
        for (int k = 0; k < AFM_MAP_LAYER_COUNT; ++k) {
            int rc = afm_grid_create(&g[k], static_cast<int>(nx), static_cast<int>(ny), res,
                                     meta["origin"][0].get<double>(), meta["origin"][1].get<double>(), 0.0f);
            if (rc != AFM_OK) {
                for (int i = 0; i < k; ++i)
                    afm_grid_free(&g[i]);
                fail(rc == AFM_ENOMEM ? AFM_ENOMEM : AFM_EFORMAT, "%s: %s", path, afm_error_detail());
            }
            const unsigned char *p = reinterpret_cast<const unsigned char *>(all.data()) + l3 + 1 + k * cells * 4;
            for (size_t i = 0; i < cells; ++i)
                g[k].cells[i] = get_le32(p + 4 * i);
        }
        const std::string n = meta["affordance"].get<std::string>();
        std::snprintf(name, 64, "%s", n.c_str());
        for (int k = 0; k < AFM_MAP_LAYER_COUNT; ++k)
            out[k] = g[k];
    });
}

int afm_map_skeletons_load(const char *path, const char *affordance, afm_map_skeleton_t **out, size_t *n) {
    return afm::guard([&] {
        if (!path || !affordance || !out || !n)
            fail(AFM_EINVAL, "afm_map_skeletons_load: NULL argument");
        const std::string file(path);
        json j = json::parse(afm::io::read_file(file), nullptr, false);
        if (j.is_discarded() || !j.is_object())
            fail(AFM_EFORMAT, "%s: not JSON", path);
        if (text(j, "format") != kSkeletonsFormat)
            fail(AFM_EFORMAT, "%s: \"format\" must be \"%s\"", path, kSkeletonsFormat);
        if (!j.contains("affordances") || !j["affordances"].is_array())
            fail(AFM_EFORMAT, "%s: \"affordances\" must be an array", path);
        for (const json &a : j["affordances"]) {
            if (!a.is_object() || text(a, "name") != affordance)
                continue;
            if (!a.contains("skeletons") || !a["skeletons"].is_array())
                fail(AFM_EFORMAT, "%s: %s: \"skeletons\" must be an array", path, affordance);
            const json &list = a["skeletons"];
            afm_map_skeleton_t *v =
                static_cast<afm_map_skeleton_t *>(std::malloc(std::max<size_t>(1, list.size()) * sizeof *v));
            if (!v)
                throw std::bad_alloc();
            try {
                for (size_t i = 0; i < list.size(); ++i) {
                    const json &s = list[i];
                    if (!s.is_object())
                        fail(AFM_EFORMAT, "%s: %s: skeleton %zu is not an object", path, affordance, i);
                    const std::string ctx = file + ": skeleton " + std::to_string(i);
                    v[i].x = static_cast<float>(number(s, "x", ctx));
                    v[i].y = static_cast<float>(number(s, "y", ctx));
                    v[i].z = static_cast<float>(number(s, "z", ctx));
                    v[i].theta = static_cast<float>(number(s, "theta", ctx));
                    v[i].score = static_cast<float>(number(s, "score", ctx));
                    v[i].probability = static_cast<float>(number(s, "probability", ctx));
                    v[i].collides = s.contains("collides") && s["collides"].is_boolean() && s["collides"].get<bool>() ? 1 : 0;
                }
            } catch (...) {
                std::free(v);
                throw;
            }
            *out = v;
            *n = list.size();
            return;
        }
        fail(AFM_ENOTFOUND, "%s: no affordance \"%s\"", path, affordance);
    });
}

} // extern "C"
