// The JSON label file (docs/labels.md): region labels and expanded poses.
// Parsed with nlohmann/json (Debian's nlohmann-json3-dev); written by hand so
// that the file reads well (one region or pose per line) and numbers use the
// shortest form that reads back to the same double.
#include "labels/labels_impl.h"

#include "common/internal.h"
#include "common/file_io.h"

#include <nlohmann/json.hpp>

#include <charconv>
#include <cmath>
#include <cstring>
#include <memory>

using afm::fail;
using nlohmann::json;

namespace {

constexpr int kVersion = 1;

// Shortest round-trip form; "-0.0" for negative zero (JSON readers take "-0"
// for the integer 0).
std::string num(double v) {
    if (v == 0 && std::signbit(v))
        return "-0.0";
    char buf[32];
    auto r = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, r.ptr);
}

std::string quoted(const char *s) {
    std::string out = "\"";
    for (const char *p = s; *p; ++p) {
        unsigned char c = static_cast<unsigned char>(*p);
        if (c == '"' || c == '\\') {
            out += '\\';
            out += *p;
        } else if (c < 0x20) {
            out += afm::format("\\u%04x", c);
        } else {
            out += *p;
        }
    }
    return out + "\"";
}

std::string region_json(const afm_region_t &r) {
    return "{\"center\": [" + num(r.cx) + ", " + num(r.cy) + "], \"size\": [" + num(r.length) + ", " +
           num(r.width) + "], \"yaw\": " + num(r.yaw) + ", \"z\": [" + num(r.zmin) + ", " + num(r.zmax) + "]}";
}

// Reading, with the JSON path of each value for error messages.
struct Reader {
    std::string file;

    [[noreturn]] void bad(const std::string &path, const char *what) const {
        fail(AFM_EFORMAT, "%s: %s: %s", file.c_str(), path.c_str(), what);
    }
    const json &member(const json &o, const char *key, const std::string &path) const {
        if (!o.is_object())
            bad(path, "expected an object");
        auto it = o.find(key);
        if (it == o.end())
            bad(path + "." + key, "missing");
        return *it;
    }
    double number(const json &v, const std::string &path) const {
        if (!v.is_number())
            bad(path, "expected a number");
        double d = v.get<double>();
        if (!std::isfinite(d))
            bad(path, "not finite");
        return d;
    }
    void pair(const json &v, const std::string &path, double &a, double &b) const {
        if (!v.is_array() || v.size() != 2)
            bad(path, "expected [a, b]");
        a = number(v[0], path + "[0]");
        b = number(v[1], path + "[1]");
    }
    void name(const json &v, const std::string &path, char *out, size_t cap) const {
        if (!v.is_string())
            bad(path, "expected a string");
        const std::string &s = v.get_ref<const std::string &>();
        if (s.size() >= cap)
            bad(path, afm::format("longer than %zu bytes", cap - 1).c_str());
        if (s.find('\0') != std::string::npos)
            bad(path, "contains a NUL byte");
        std::memcpy(out, s.c_str(), s.size() + 1);
    }
    afm_region_t region(const json &v, const std::string &path) const {
        afm_region_t r;
        pair(member(v, "center", path), path + ".center", r.cx, r.cy);
        pair(member(v, "size", path), path + ".size", r.length, r.width);
        r.yaw = number(member(v, "yaw", path), path + ".yaw");
        pair(member(v, "z", path), path + ".z", r.zmin, r.zmax);
        return r;
    }
};

// {"affordance": [[x, y, z, theta], ...], ...} of the sets' list `which`.
std::string pose_lists(const afm_labels_t *labels, std::vector<afm_pose_t> afm_labels::PoseSet::*which) {
    std::string s = "{";
    for (size_t k = 0; k < labels->pose_sets.size(); ++k) {
        const afm_labels::PoseSet &set = labels->pose_sets[k];
        const std::vector<afm_pose_t> &list = set.*which;
        s += k ? ",\n" : "\n";
        s += "    " + quoted(set.affordance.c_str()) + ": [";
        for (size_t i = 0; i < list.size(); ++i) {
            const afm_pose_t &p = list[i];
            s += i ? ",\n      " : "\n      ";
            s += "[" + num(p.x) + ", " + num(p.y) + ", " + num(p.z) + ", " + num(p.theta) + "]";
        }
        s += list.empty() ? "]" : "\n    ]";
    }
    s += labels->pose_sets.empty() ? "}" : "\n  }";
    return s;
}

afm_labels_t *parse(const char *text, size_t len, const std::string &file) {
    Reader rd{file};
    json doc;
    try {
        doc = json::parse(text, text + len);
    } catch (const json::parse_error &e) {
        fail(AFM_EFORMAT, "%s: not valid JSON at byte %zu", file.c_str(), static_cast<size_t>(e.byte));
    }
    const json &fmt = rd.member(doc, "format", "$");
    if (!fmt.is_string() || fmt.get<std::string>() != "afm-labels")
        rd.bad("$.format", "expected \"afm-labels\"");
    const json &ver = rd.member(doc, "version", "$");
    if (!ver.is_number_integer())
        rd.bad("$.version", "expected an integer");
    if (ver.get<long long>() > kVersion || ver.get<long long>() < 1)
        fail(AFM_EUNSUPPORTED, "%s: label format version %lld; this afm reads version %d", file.c_str(),
             ver.get<long long>(), kVersion);

    auto labels = std::unique_ptr<afm_labels_t, void (*)(afm_labels_t *)>(new afm_labels(), afm_labels_destroy);
    if (doc.contains("regions")) {
        const json &regions = doc["regions"];
        if (!regions.is_array())
            rd.bad("$.regions", "expected an array");
        for (size_t i = 0; i < regions.size(); ++i) {
            const std::string path = afm::format("$.regions[%zu]", i);
            const json &r = regions[i];
            afm_region_label_t l;
            std::memset(&l, 0, sizeof l);
            rd.name(rd.member(r, "affordance", path), path + ".affordance", l.affordance, sizeof l.affordance);
            if (r.is_object() && r.contains("source"))
                rd.name(r["source"], path + ".source", l.source, sizeof l.source);
            l.hips = rd.region(rd.member(r, "hips", path), path + ".hips");
            l.feet = rd.region(rd.member(r, "feet", path), path + ".feet");
            if (r.contains("work_surface")) {
                l.has_work_surface = 1;
                l.work_surface = rd.region(r["work_surface"], path + ".work_surface");
            }
            if (r.contains("dont_care")) {
                if (!r["dont_care"].is_boolean())
                    rd.bad(path + ".dont_care", "expected true or false");
                l.dont_care = r["dont_care"].get<bool>() ? 1 : 0;
            }
            try {
                afm::labels::check_region_label(l, path);
            } catch (const afm::Error &e) {
                fail(AFM_EFORMAT, "%s: %s", file.c_str(), e.what());
            }
            labels->regions.push_back(l);
        }
    }
    // "poses" (positive) and "ignore" (don't-care), alike.
    for (const char *key : {"poses", "ignore"}) {
        if (!doc.contains(key))
            continue;
        const json &poses = doc[key];
        const std::string top = std::string("$.") + key;
        if (!poses.is_object())
            rd.bad(top, "expected an object of affordance: [[x, y, z, theta], ...]");
        for (auto it = poses.begin(); it != poses.end(); ++it) {
            const std::string path = top + "." + it.key();
            if (it.key().empty() || it.key().size() >= AFM_LABEL_NAME_MAX)
                rd.bad(path, "affordance name empty or too long");
            if (!it.value().is_array())
                rd.bad(path, "expected an array");
            afm_labels::PoseSet &set = labels->get(it.key());
            std::vector<afm_pose_t> &list = std::strcmp(key, "poses") == 0 ? set.poses : set.ignored;
            list.clear();
            for (size_t i = 0; i < it.value().size(); ++i) {
                const json &p = it.value()[i];
                const std::string pp = afm::format("%s[%zu]", path.c_str(), i);
                if (!p.is_array() || p.size() != 4)
                    rd.bad(pp, "expected [x, y, z, theta]");
                list.push_back(afm_pose_t{rd.number(p[0], pp), rd.number(p[1], pp), rd.number(p[2], pp),
                                          rd.number(p[3], pp)});
            }
        }
    }
    return labels.release();
}

} // namespace

extern "C" {

int afm_labels_parse(const char *text, size_t len, const char *name, afm_labels_t **out) {
    return afm::guard([&] {
        if ((!text && len > 0) || !out)
            fail(AFM_EINVAL, "afm_labels_parse: NULL argument");
        *out = parse(text ? text : "", len, name ? name : "<labels>");
    });
}

int afm_labels_load(const char *path, afm_labels_t **out) {
    return afm::guard([&] {
        if (!path || !out)
            fail(AFM_EINVAL, "afm_labels_load: NULL argument");
        std::string bytes = afm::io::read_file(path);
        *out = parse(bytes.data(), bytes.size(), path);
    });
}

int afm_labels_save(const afm_labels_t *labels, const char *scene_name, const char *path) {
    return afm::guard([&] {
        if (!labels || !path)
            fail(AFM_EINVAL, "afm_labels_save: NULL argument");
        std::string s = "{\n  \"format\": \"afm-labels\",\n  \"version\": " + std::to_string(kVersion) + ",\n";
        if (scene_name)
            s += "  \"scene\": " + quoted(scene_name) + ",\n";
        s += "  \"regions\": [";
        for (size_t i = 0; i < labels->regions.size(); ++i) {
            const afm_region_label_t &l = labels->regions[i];
            s += i ? ",\n" : "\n";
            s += "    {\"affordance\": " + quoted(l.affordance) + ", \"source\": " + quoted(l.source) +
                 ",\n     \"hips\": " + region_json(l.hips) + ",\n     \"feet\": " + region_json(l.feet);
            if (l.has_work_surface)
                s += ",\n     \"work_surface\": " + region_json(l.work_surface);
            if (l.dont_care)
                s += ",\n     \"dont_care\": true";
            s += "}";
        }
        s += labels->regions.empty() ? "],\n" : "\n  ],\n";
        // "ignore" only when some affordance has ignored poses: files
        // without don't-care labels stay as they were.
        bool any_ignored = false;
        for (const afm_labels::PoseSet &set : labels->pose_sets)
            any_ignored = any_ignored || !set.ignored.empty();
        s += "  \"poses\": " + pose_lists(labels, &afm_labels::PoseSet::poses);
        if (any_ignored)
            s += ",\n  \"ignore\": " + pose_lists(labels, &afm_labels::PoseSet::ignored);
        s += "\n}\n";
        afm::io::write_file_atomic(path, s);
    });
}

} // extern "C"
