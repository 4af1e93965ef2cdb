// The model file (docs/formats.md): a two-line header — format and version,
// then an FNV-1a 64 checksum of every byte after it — and a JSON body with
// every number in the shortest form that reads back to the same value, so a
// saved model reloads bit for bit and a corrupt or truncated one is refused.
#include "model/model_impl.h"

#include "common/checksum.h"
#include "common/internal.h"
#include "common/file_io.h"

#include <nlohmann/json.hpp>

#include <charconv>
#include <cmath>
#include <cstring>
#include <memory>

using afm::fail;
using nlohmann::json;

using afm::fnv1a64;

namespace {

constexpr int kVersion = 1;
const char kMagic[] = "afm-model";

// Shortest round-trip form; "-0.0" for negative zero, which JSON readers
// would otherwise take for the integer 0 and lose the sign of.
template <typename T> std::string num(T v) {
    if (v == 0 && std::signbit(v))
        return "-0.0";
    char buf[40];
    auto r = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, r.ptr);
}

std::string quoted(const char *s) { return json(std::string(s)).dump(); }

std::string body_of(const afm_model &m) {
    std::string s = "{\"affordances\": [";
    for (size_t e = 0; e < m.entries.size(); ++e) {
        const afm_model_affordance_t &a = m.entries[e].a;
        s += e ? ",\n" : "\n";
        s += " {\"name\": " + quoted(a.skeleton.name) + ",\n";
        s += "  \"skeleton\": {\"torso_height\": " + num(a.skeleton.torso_height) + ", \"joints\": [";
        for (int j = 0; j < AFM_JOINT_COUNT; ++j)
            s += std::string(j ? ", " : "") + "[" + num(a.skeleton.joints[j][0]) + ", " + num(a.skeleton.joints[j][1]) +
                 ", " + num(a.skeleton.joints[j][2]) + "]";
        s += "]},\n";
        s += "  \"layout\": {\"version\": " + std::to_string(a.layout.version) +
             ", \"cube_cells\": " + std::to_string(a.layout.cube_cells) +
             ", \"cube_cell_size\": " + num(a.layout.cube_cell_size) +
             ", \"squares\": " + std::to_string(a.layout.squares) +
             ", \"n_features\": " + std::to_string(a.layout.n_features) + "},\n";
        s += "  \"grid\": {\"theta_steps\": " + std::to_string(a.theta_steps) +
             ", \"z_levels\": " + std::to_string(a.z_levels) + "},\n";
        s += "  \"classifier\": {\"learner\": " + quoted(a.learner) + ", \"c\": " + num(a.c) +
             ", \"bias\": " + num(a.bias) + ", \"threshold\": " + num(a.threshold) + ",\n   \"weights\": [";
        for (int i = 0; i < a.layout.n_features; ++i)
            s += (i ? (i % 10 ? ", " : ",\n    ") : "") + num(a.weights[i]);
        s += "]},\n";
        s += "  \"calibration\": {\"platt_a\": " + num(a.platt_a) + ", \"platt_b\": " + num(a.platt_b) + "},\n";
        s += "  \"training\": {\"data\": " + quoted(a.trained_on) + ", \"at\": " + quoted(a.trained_at) +
             ", \"valid_f1\": " + (std::isfinite(a.valid_f1) ? num(a.valid_f1) : std::string("null")) + "}}";
    }
    s += "\n]}\n";
    return s;
}

struct Reader {
    std::string file;
    [[noreturn]] void bad(const std::string &path, const char *what) const {
        fail(AFM_EFORMAT, "%s: %s: %s", file.c_str(), path.c_str(), what);
    }
    const json &at(const json &o, const char *key, const std::string &path) const {
        if (!o.is_object() || !o.contains(key))
            bad(path + "." + key, "missing");
        return o[key];
    }
    double number(const json &v, const std::string &path) const {
        if (!v.is_number())
            bad(path, "expected a number");
        return v.get<double>();
    }
    int integer(const json &v, const std::string &path) const {
        if (!v.is_number_integer())
            bad(path, "expected an integer");
        const long long x = v.get<long long>();
        if (x < -1000000000 || x > 1000000000)
            bad(path, "out of range");
        return static_cast<int>(x);
    }
    void text(const json &v, const std::string &path, char *out, size_t cap) const {
        if (!v.is_string())
            bad(path, "expected a string");
        const std::string &s = v.get_ref<const std::string &>();
        if (s.size() >= cap || s.find('\0') != std::string::npos)
            bad(path, "too long or holds a NUL byte");
        std::memcpy(out, s.c_str(), s.size() + 1);
    }
};

afm_model_t *parse(const char *bytes, size_t len, const std::string &file) {
    Reader rd{file};
    const std::string all(bytes, len);
    const size_t l1 = all.find('\n'), l2 = l1 == std::string::npos ? l1 : all.find('\n', l1 + 1);
    if (l2 == std::string::npos || all.compare(0, sizeof kMagic - 1, kMagic) != 0)
        fail(AFM_EFORMAT, "%s: not an afm model file (no \"%s VERSION\" and checksum lines)", file.c_str(), kMagic);
    const int version = std::atoi(all.c_str() + sizeof kMagic);
    if (version < 1)
        fail(AFM_EFORMAT, "%s: bad format version line", file.c_str());
    if (version > kVersion)
        fail(AFM_EUNSUPPORTED, "%s: model format version %d; this afm reads version %d", file.c_str(), version,
             kVersion);
    const std::string sum = all.substr(l1 + 1, l2 - l1 - 1);
    char want[32];
    std::snprintf(want, sizeof want, "fnv1a64 %016llx",
                  static_cast<unsigned long long>(fnv1a64(all.data() + l2 + 1, all.size() - l2 - 1)));
    if (sum != want)
        fail(AFM_EFORMAT, "%s: checksum mismatch: the file is corrupt or truncated (header says '%s', content gives '%s')",
             file.c_str(), sum.c_str(), want);
    json doc;
    try {
        doc = json::parse(all.begin() + static_cast<long>(l2 + 1), all.end());
    } catch (const json::parse_error &e) {
        fail(AFM_EFORMAT, "%s: body is not valid JSON (byte %zu)", file.c_str(), static_cast<size_t>(e.byte));
    }
    std::unique_ptr<afm_model_t, void (*)(afm_model_t *)> m(new afm_model(), afm_model_destroy);
    const json &list = rd.at(doc, "affordances", "$");
    if (!list.is_array())
        rd.bad("$.affordances", "expected an array");
    for (size_t i = 0; i < list.size(); ++i) {
        const std::string p = afm::format("$.affordances[%zu]", i);
        const json &e = list[i];
        afm_model_affordance_t a;
        std::memset(&a, 0, sizeof a);
        rd.text(rd.at(e, "name", p), p + ".name", a.skeleton.name, sizeof a.skeleton.name);
        const json &sk = rd.at(e, "skeleton", p);
        a.skeleton.torso_height = static_cast<float>(rd.number(rd.at(sk, "torso_height", p + ".skeleton"), p));
        const json &joints = rd.at(sk, "joints", p + ".skeleton");
        if (!joints.is_array() || joints.size() != AFM_JOINT_COUNT)
            rd.bad(p + ".skeleton.joints", "expected 15 joints");
        for (int j = 0; j < AFM_JOINT_COUNT; ++j) {
            if (!joints[j].is_array() || joints[j].size() != 3)
                rd.bad(p + ".skeleton.joints", "expected [x, y, z]");
            for (int k = 0; k < 3; ++k)
                a.skeleton.joints[j][k] = static_cast<float>(rd.number(joints[j][k], p + ".skeleton.joints"));
        }
        const json &lay = rd.at(e, "layout", p);
        const int lv = rd.integer(rd.at(lay, "version", p + ".layout"), p + ".layout.version");
        const int cells = rd.integer(rd.at(lay, "cube_cells", p + ".layout"), p + ".layout.cube_cells");
        const float cs = static_cast<float>(rd.number(rd.at(lay, "cube_cell_size", p + ".layout"), p));
        const int nf = rd.integer(rd.at(lay, "n_features", p + ".layout"), p + ".layout.n_features");
        // Version 1 is version 2 without squares (features.h).
        const int sq = lv == 1 ? 0 : rd.integer(rd.at(lay, "squares", p + ".layout"), p + ".layout.squares");
        if ((lv != 1 && lv != AFM_FEATURE_LAYOUT_VERSION) || afm_feature_layout_init(&a.layout, cells, cs) != AFM_OK ||
            afm_feature_layout_set_squares(&a.layout, sq) != AFM_OK || a.layout.n_features != nf)
            fail(AFM_EMISMATCH,
                 "%s: %s: feature layout (version %d, %d cells of %g m, squares %d, %d features) is not one this "
                 "afm computes (version %d)",
                 file.c_str(), p.c_str(), lv, cells, static_cast<double>(cs), sq, nf, AFM_FEATURE_LAYOUT_VERSION);
        const json &grid = rd.at(e, "grid", p);
        a.theta_steps = rd.integer(rd.at(grid, "theta_steps", p + ".grid"), p + ".grid.theta_steps");
        a.z_levels = rd.integer(rd.at(grid, "z_levels", p + ".grid"), p + ".grid.z_levels");
        const json &cl = rd.at(e, "classifier", p);
        rd.text(rd.at(cl, "learner", p + ".classifier"), p + ".classifier.learner", a.learner, sizeof a.learner);
        a.c = rd.number(rd.at(cl, "c", p + ".classifier"), p + ".classifier.c");
        a.bias = static_cast<float>(rd.number(rd.at(cl, "bias", p + ".classifier"), p + ".classifier.bias"));
        a.threshold = static_cast<float>(rd.number(rd.at(cl, "threshold", p + ".classifier"), p));
        const json &w = rd.at(cl, "weights", p + ".classifier");
        if (!w.is_array() || static_cast<int>(w.size()) != a.layout.n_features)
            rd.bad(p + ".classifier.weights", "expected n_features numbers");
        std::vector<float> weights(w.size());
        for (size_t k = 0; k < w.size(); ++k)
            weights[k] = static_cast<float>(rd.number(w[k], p + ".classifier.weights"));
        a.weights = weights.data();
        const json &cal = rd.at(e, "calibration", p);
        a.platt_a = rd.number(rd.at(cal, "platt_a", p + ".calibration"), p + ".calibration.platt_a");
        a.platt_b = rd.number(rd.at(cal, "platt_b", p + ".calibration"), p + ".calibration.platt_b");
        const json &tr = rd.at(e, "training", p);
        rd.text(rd.at(tr, "data", p + ".training"), p + ".training.data", a.trained_on, sizeof a.trained_on);
        rd.text(rd.at(tr, "at", p + ".training"), p + ".training.at", a.trained_at, sizeof a.trained_at);
        const json &vf = rd.at(tr, "valid_f1", p + ".training");
        a.valid_f1 = vf.is_null() ? NAN : rd.number(vf, p + ".training.valid_f1");
        try {
            afm::model::check_affordance(a);
        } catch (const afm::Error &err) {
            fail(err.code() == AFM_EMISMATCH ? AFM_EMISMATCH : AFM_EFORMAT, "%s: %s", file.c_str(), err.what());
        }
        if (afm_model_add(m.get(), &a) != AFM_OK)
            fail(AFM_EFORMAT, "%s: %s", file.c_str(), afm_error_detail());
    }
    return m.release();
}

} // namespace

extern "C" {

int afm_model_save(const afm_model_t *model, const char *path) {
    return afm::guard([&] {
        if (!model || !path)
            fail(AFM_EINVAL, "afm_model_save: NULL argument");
        const std::string body = body_of(*model);
        char head[64];
        std::snprintf(head, sizeof head, "%s %d\nfnv1a64 %016llx\n", kMagic, kVersion,
                      static_cast<unsigned long long>(fnv1a64(body.data(), body.size())));
        afm::io::write_file_atomic(path, head + body);
    });
}

int afm_model_parse(const char *bytes, size_t len, const char *name, afm_model_t **out) {
    return afm::guard([&] {
        if ((!bytes && len) || !out)
            fail(AFM_EINVAL, "afm_model_parse: NULL argument");
        *out = parse(bytes ? bytes : "", len, name ? name : "<model>");
    });
}

int afm_model_load(const char *path, afm_model_t **out) {
    return afm::guard([&] {
        if (!path || !out)
            fail(AFM_EINVAL, "afm_model_load: NULL argument");
        const std::string bytes = afm::io::read_file(path);
        *out = parse(bytes.data(), bytes.size(), path);
    });
}

} // extern "C"
