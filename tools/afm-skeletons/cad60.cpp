// Reading CAD-60 segment and raw files; see cad60.h.
#include "cad60.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <dirent.h>
#include <fstream>
#include <stdexcept>

namespace cad60 {
namespace {

[[noreturn]] void bad(const std::string &path, int line, const std::string &msg) {
    throw std::runtime_error(path + ":" + std::to_string(line) + ": " + msg);
}

// Splits a line into numbers separated by blanks (or commas when comma is
// set); reports the first token that is not a finite number.
std::vector<double> numbers(const std::string &s, bool comma, const std::string &path, int line) {
    std::vector<double> v;
    const char *p = s.c_str();
    while (*p) {
        while (*p == ' ' || *p == '\t' || *p == '\r' || (comma && *p == ','))
            ++p;
        if (!*p)
            break;
        char *end = nullptr;
        double x = std::strtod(p, &end);
        bool sep_ok = *end == '\0' || *end == ' ' || *end == '\t' || *end == '\r' || (comma && *end == ',');
        if (end == p || !sep_ok || !std::isfinite(x)) {
            const char *q = p;
            while (*q && *q != ' ' && *q != '\t' && *q != ',')
                ++q;
            bad(path, line, "'" + std::string(p, std::min<size_t>(static_cast<size_t>(q - p), 40)) +
                                "' is not a finite number");
        }
        v.push_back(x);
        p = end;
    }
    return v;
}

// Activity code to group (data README: a09/a10 couch, a16 computer, a03
// whiteboard, a11/a12 cooking at a counter). -1 for activities not used.
int group_of(const std::string &code) {
    if (code == "a09" || code == "a10")
        return SITTING_RELAXING;
    if (code == "a16")
        return SITTING_WORKING;
    if (code == "a03" || code == "a11" || code == "a12")
        return STANDING_WORKING;
    return -1;
}

// Whole recordings of person 1 (data README).
int raw_group(const std::string &id) {
    if (id == "0512174643")
        return SITTING_RELAXING;
    if (id == "0512170134")
        return SITTING_WORKING;
    if (id == "0512171207")
        return STANDING_WORKING;
    return -1;
}

// A joint the tracker lost is recorded as exactly (0, 0, 0).
bool tracked(const Frame &f) {
    for (const auto &q : f.p)
        if (q[0] == 0 && q[1] == 0 && q[2] == 0)
            return false;
    return true;
}

bool ends_with(const std::string &s, const std::string &t) {
    return s.size() >= t.size() && s.compare(s.size() - t.size(), t.size(), t) == 0;
}

} // namespace

const char *group_name(int g) {
    static const char *const names[GROUP_COUNT] = {"sitting-relaxing", "sitting-working", "standing-working"};
    return g >= 0 && g < GROUP_COUNT ? names[g] : "?";
}

void read_segment(const std::string &path, Recording &rec) {
    std::ifstream in(path);
    if (!in)
        throw std::runtime_error(path + ": cannot open: " + std::strerror(errno));
    std::string s;
    int line = 0, joint = 0;
    Frame f{};
    while (std::getline(in, s)) {
        ++line;
        std::vector<double> v = numbers(s, false, path, line);
        if (v.empty())
            continue;
        // The first joint of a frame may carry the frame number as a 4th
        // value; in some files that field is empty, so 12 numbers are fine
        // there too.
        if (v.size() != 12 && !(joint == 0 && v.size() == 13))
            bad(path, line,
                "expected " + std::string(joint == 0 ? "12 or 13" : "12") + " numbers for joint '" +
                    afm_joint_name(joint) + "' (x y z, " + (joint == 0 ? "[frame number,] " : "") +
                    "9 orientation values), found " + std::to_string(v.size()));
        for (int c = 0; c < 3; ++c)
            f.p[joint][c] = static_cast<float>(v[static_cast<size_t>(c)]);
        if (++joint == AFM_JOINT_COUNT) {
            if (tracked(f))
                rec.frames.push_back(f);
            else
                ++rec.dropped;
            joint = 0;
        }
    }
    if (in.bad())
        throw std::runtime_error(path + ": read error");
    if (joint != 0)
        bad(path, line, "file ends inside a frame (" + std::to_string(joint) + " of 15 joint lines)");
    if (rec.frames.empty() && rec.dropped == 0)
        throw std::runtime_error(path + ": no frames");
    rec.floor_block = rec.frames.size();
}

void read_raw(const std::string &path, Recording &rec) {
    std::ifstream in(path);
    if (!in)
        throw std::runtime_error(path + ": cannot open: " + std::strerror(errno));
    std::string s;
    int line = 0;
    while (std::getline(in, s)) {
        ++line;
        std::vector<double> v = numbers(s, true, path, line);
        if (v.empty())
            continue;
        if (v.size() != 171)
            bad(path, line, "expected 171 comma-separated values, found " + std::to_string(v.size()));
        // frame id; 11 joints x (9 orientation, confidence, x y z, confidence);
        // 4 joints x (x y z, confidence).
        Frame f{};
        bool ok = true;
        for (int j = 0; j < AFM_JOINT_COUNT; ++j) {
            size_t at = j < 11 ? 1 + static_cast<size_t>(j) * 14 + 10 : 155 + static_cast<size_t>(j - 11) * 4;
            for (int c = 0; c < 3; ++c)
                f.p[j][c] = static_cast<float>(v[at + static_cast<size_t>(c)]);
            ok = ok && v[at + 3] > 0;
        }
        if (ok && tracked(f))
            rec.frames.push_back(f);
        else
            ++rec.dropped;
    }
    if (in.bad())
        throw std::runtime_error(path + ": read error");
}

std::vector<Recording> read_dir(const std::string &dir, bool include_raw) {
    DIR *d = opendir(dir.c_str());
    if (!d)
        throw std::runtime_error(dir + ": cannot open directory: " + std::strerror(errno));
    std::vector<std::string> names;
    while (dirent *e = readdir(d))
        names.push_back(e->d_name);
    closedir(d);
    std::sort(names.begin(), names.end());

    std::vector<Recording> out;
    for (const std::string &n : names) {
        Recording rec;
        rec.path = dir + "/" + n;
        // aNN_<activity>_<segment>_p<person>.txt
        if (n.size() > 10 && n[0] == 'a' && isdigit(static_cast<unsigned char>(n[1])) &&
            isdigit(static_cast<unsigned char>(n[2])) && n[3] == '_' && ends_with(n, ".txt") &&
            n.compare(n.size() - 7, 2, "_p") == 0 && isdigit(static_cast<unsigned char>(n[n.size() - 5]))) {
            rec.activity = n.substr(0, 3);
            rec.group = group_of(rec.activity);
            rec.person = n[n.size() - 5] - '0';
            if (rec.group < 0)
                continue;
            read_segment(rec.path, rec);
        } else if (include_raw && n.compare(0, 12, "person1_raw_") == 0 && ends_with(n, ".txt")) {
            std::string id = n.substr(12, n.size() - 16);
            rec.activity = "raw-" + id;
            rec.group = raw_group(id);
            rec.person = 1;
            if (rec.group < 0)
                continue;
            read_raw(rec.path, rec);
        } else {
            continue;
        }
        out.push_back(std::move(rec));
    }
    if (out.empty())
        throw std::runtime_error(dir + ": no CAD-60 recordings of activities a03, a09, a10, a11, a12 or a16");
    return out;
}

} // namespace cad60
