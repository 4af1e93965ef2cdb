// Reading Scan2CAD's annotation (Avetisyan et al., "Scan2CAD: Learning CAD
// Model Alignment in RGB-D Scans", CVPR 2019; github.com/skanti/Scan2CAD).
// A model's 9-DoF pose maps CAD coordinates to Scan2CAD's world frame; the
// alignment's own "trs" maps the scan into that world, so the model in scan
// coordinates is inv(T_scan) * T_cad.
#include "scan2cad.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace scan2cad {
namespace {

using nlohmann::json;

struct Reader {
    std::string file;

    [[noreturn]] void bad(const std::string &where, const std::string &what) const {
        throw std::runtime_error(file + ": " + where + ": " + what);
    }
    const json &member(const json &o, const char *key, const std::string &where) const {
        if (!o.is_object())
            bad(where, "expected an object");
        auto it = o.find(key);
        if (it == o.end())
            bad(where + "." + key, "missing");
        return *it;
    }
    Eigen::VectorXd numbers(const json &v, size_t n, const std::string &where) const {
        if (!v.is_array() || v.size() != n)
            bad(where, "expected an array of " + std::to_string(n) + " numbers");
        Eigen::VectorXd out(static_cast<Eigen::Index>(n));
        for (size_t i = 0; i < n; ++i) {
            if (!v[i].is_number() || !std::isfinite(v[i].get<double>()))
                bad(where + "[" + std::to_string(i) + "]", "expected a finite number");
            out[static_cast<Eigen::Index>(i)] = v[i].get<double>();
        }
        return out;
    }
    // T = translate(t) * rotate(q) * scale(s), Scan2CAD's make_M_from_tqs.
    Eigen::Affine3d trs(const json &o, const std::string &where) const {
        const Eigen::VectorXd t = numbers(member(o, "translation", where), 3, where + ".translation");
        const Eigen::VectorXd q = numbers(member(o, "rotation", where), 4, where + ".rotation");
        const Eigen::VectorXd s = numbers(member(o, "scale", where), 3, where + ".scale");
        const Eigen::Quaterniond quat(q[0], q[1], q[2], q[3]); // w first
        if (!(quat.norm() > 1e-6))
            bad(where + ".rotation", "a zero quaternion");
        if (!(std::fabs(s[0]) > 1e-9 && std::fabs(s[1]) > 1e-9 && std::fabs(s[2]) > 1e-9))
            bad(where + ".scale", "a zero scale");
        Eigen::Affine3d m = Eigen::Affine3d::Identity();
        m.translate(Eigen::Vector3d(t[0], t[1], t[2]));
        m.rotate(quat.normalized());
        m.scale(Eigen::Vector3d(s[0], s[1], s[2]));
        return m;
    }
};

} // namespace

double CadObject::axis_yaw(int a, int s) const {
    const Eigen::Vector3d v = pose.linear().col(a) * s;
    return std::atan2(v.y(), v.x());
}

std::vector<CadObject> read_annotation(const std::string &path) {
    std::ifstream in(path, std::ios::binary);
    if (!in)
        throw std::runtime_error(path + ": cannot read the annotation");
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string text = ss.str();
    Reader rd{path};
    json doc;
    try {
        doc = json::parse(text);
    } catch (const json::parse_error &e) {
        throw std::runtime_error(path + ": not valid JSON at byte " + std::to_string(e.byte));
    }
    std::string where = "$";
    if (doc.is_array()) {
        if (doc.empty())
            rd.bad(where, "an empty list of alignments");
        doc = json(doc[0]);
        where = "$[0]";
    }
    const Eigen::Affine3d scan = rd.trs(rd.member(doc, "trs", where), where + ".trs");
    const Eigen::Affine3d scan_inv = scan.inverse();
    const json &models = rd.member(doc, "aligned_models", where);
    if (!models.is_array())
        rd.bad(where + ".aligned_models", "expected an array");
    std::vector<CadObject> out;
    for (size_t i = 0; i < models.size(); ++i) {
        const std::string w = where + ".aligned_models[" + std::to_string(i) + "]";
        const json &m = models[i];
        CadObject o;
        o.index = static_cast<int>(i);
        const json &cat = rd.member(m, "catid_cad", w);
        if (!cat.is_string())
            rd.bad(w + ".catid_cad", "expected a string");
        o.catid = cat.get<std::string>();
        if (m.contains("id_cad") && m["id_cad"].is_string())
            o.id_cad = m["id_cad"].get<std::string>();
        o.pose = scan_inv * rd.trs(rd.member(m, "trs", w), w + ".trs");
        Eigen::Vector3d c = Eigen::Vector3d::Zero();
        if (m.contains("center")) {
            const Eigen::VectorXd v = rd.numbers(m["center"], 3, w + ".center");
            c = Eigen::Vector3d(v[0], v[1], v[2]);
        }
        o.centre = o.pose * c;
        out.push_back(o);
    }
    return out;
}

} // namespace scan2cad
