// The text format of skeleton templates (docs/skeletons.md): reading it from
// a file or memory and writing it atomically.
//
//   # afm skeleton templates v1
//   template sitting-working
//   torso_height 0.612
//   joint head 0.051 0.002 0.602
//   ...                      (all 15 joints by name, any order, each once)
//   end
//
// '#' starts a comment that runs to the end of the line; blank lines are
// ignored; a file holds any number of templates. Numbers are decimal, as C
// prints them (no leading '+'); they are written in the shortest form that
// reads back to the same float, so save-then-load is exact.
//
// A torso joint off the origin by more than kTorsoTolerance is refused, not
// re-centred: torso_height and the pose z of eq. 3.21 refer to the torso, so
// such a file was written in another frame and moving it silently would hide
// that. Within the tolerance the torso is stored as exactly (0, 0, 0).
#include "afm/body.h"
#include "common/file_io.h"
#include "common/internal.h"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

namespace {

const float kTorsoTolerance = 1e-4f;

bool valid_name_char(char ch) {
    return (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') || ch == '-' ||
           ch == '_' || ch == '.';
}

// Checks a template name; returns "" if valid or what is wrong with it.
std::string name_problem(const std::string &name) {
    if (name.empty())
        return "empty template name";
    if (name.size() >= AFM_SKELETON_NAME_MAX)
        return afm::format("template name '%.60s%s' is longer than %d characters", name.c_str(),
                           name.size() > 60 ? "..." : "", AFM_SKELETON_NAME_MAX - 1);
    for (char ch : name)
        if (!valid_name_char(ch))
            return afm::format("template name '%s' may only hold letters, digits, '-', '_' and '.'", name.c_str());
    return "";
}

int joint_by_name(const std::string &s) {
    for (int j = 0; j < AFM_JOINT_COUNT; ++j)
        if (s == afm_joint_name(j))
            return j;
    return -1;
}

class Parser {
  public:
    Parser(const char *text, size_t len, const char *name) : text_(text), len_(len), file_(name ? name : "<text>") {}

    std::vector<afm_skeleton_t> run() {
        size_t pos = 0;
        while (pos < len_) {
            size_t end = pos;
            while (end < len_ && text_[end] != '\n')
                ++end;
            ++line_;
            line(std::string(text_ + pos, end - pos));
            pos = end + 1;
        }
        if (open_)
            fail_at(open_line_, afm::format("template '%s' has no 'end'", cur_.name));
        return out_;
    }

  private:
    [[noreturn]] void fail_at(int line, const std::string &msg) {
        afm::fail(AFM_EFORMAT, "%s:%d: %s", file_.c_str(), line, msg.c_str());
    }
    [[noreturn]] void fail_here(const std::string &msg) { fail_at(line_, msg); }

    float number(const std::string &tok, const char *what) {
        float v = 0;
        auto r = std::from_chars(tok.data(), tok.data() + tok.size(), v, std::chars_format::general);
        if (r.ec == std::errc::result_out_of_range)
            fail_here(afm::format("%s '%s' is out of the range of a float", what, tok.c_str()));
        if (r.ec != std::errc() || r.ptr != tok.data() + tok.size())
            fail_here(afm::format("%s '%s' is not a number", what, tok.c_str()));
        if (!std::isfinite(v))
            fail_here(afm::format("%s '%s' is not finite", what, tok.c_str()));
        return v;
    }

    void line(std::string s) {
        if (s.find('\0') != std::string::npos)
            fail_here("NUL byte in text");
        size_t hash = s.find('#');
        if (hash != std::string::npos)
            s.resize(hash);
        std::vector<std::string> tok;
        size_t i = 0;
        while (i < s.size()) {
            while (i < s.size() && (s[i] == ' ' || s[i] == '\t' || s[i] == '\r'))
                ++i;
            size_t j = i;
            while (j < s.size() && s[j] != ' ' && s[j] != '\t' && s[j] != '\r')
                ++j;
            if (j > i)
                tok.push_back(s.substr(i, j - i));
            i = j;
        }
        if (tok.empty())
            return;
        const std::string &key = tok[0];
        if (!open_) {
            if (key != "template")
                fail_here(afm::format("expected 'template NAME', found '%s'", key.c_str()));
            if (tok.size() != 2)
                fail_here("expected 'template NAME'");
            std::string problem = name_problem(tok[1]);
            if (!problem.empty())
                fail_here(problem);
            for (const afm_skeleton_t &t : out_)
                if (tok[1] == t.name)
                    fail_here(afm::format("template '%s' given twice", tok[1].c_str()));
            std::memset(&cur_, 0, sizeof cur_);
            std::memcpy(cur_.name, tok[1].data(), tok[1].size());
            open_ = true;
            open_line_ = line_;
            have_height_ = false;
            for (bool &h : have_joint_)
                h = false;
            return;
        }
        if (key == "torso_height") {
            if (tok.size() != 2)
                fail_here("expected 'torso_height METRES'");
            if (have_height_)
                fail_here("torso_height given twice");
            cur_.torso_height = number(tok[1], "torso_height");
            have_height_ = true;
        } else if (key == "joint") {
            if (tok.size() != 5)
                fail_here(afm::format("expected 'joint NAME X Y Z', found %zu values", tok.size() - 1));
            int j = joint_by_name(tok[1]);
            if (j < 0)
                fail_here(afm::format("unknown joint '%.60s'", tok[1].c_str()));
            if (have_joint_[j])
                fail_here(afm::format("joint '%s' given twice", tok[1].c_str()));
            for (int c = 0; c < 3; ++c)
                cur_.joints[j][c] = number(tok[2 + static_cast<size_t>(c)], "coordinate");
            have_joint_[j] = true;
            if (j == AFM_JOINT_TORSO) {
                for (int c = 0; c < 3; ++c)
                    if (std::fabs(cur_.joints[j][c]) > kTorsoTolerance)
                        fail_here(afm::format("torso at (%g, %g, %g), but templates have the torso at the origin",
                                              cur_.joints[j][0], cur_.joints[j][1], cur_.joints[j][2]));
                cur_.joints[j][0] = cur_.joints[j][1] = cur_.joints[j][2] = 0.0f;
            }
        } else if (key == "end") {
            if (tok.size() != 1)
                fail_here("unexpected text after 'end'");
            if (!have_height_)
                fail_here(afm::format("template '%s' has no torso_height", cur_.name));
            for (int j = 0; j < AFM_JOINT_COUNT; ++j)
                if (!have_joint_[j])
                    fail_here(afm::format("template '%s' has no joint '%s'", cur_.name, afm_joint_name(j)));
            out_.push_back(cur_);
            open_ = false;
        } else if (key == "template") {
            fail_here(afm::format("'template' inside template '%s' (opened on line %d) before its 'end'", cur_.name,
                                  open_line_));
        } else {
            fail_here(afm::format("unknown keyword '%.60s'", key.c_str()));
        }
    }

    const char *text_;
    size_t len_;
    std::string file_;
    int line_ = 0;
    bool open_ = false;
    int open_line_ = 0;
    afm_skeleton_t cur_{};
    bool have_height_ = false;
    bool have_joint_[AFM_JOINT_COUNT] = {};
    std::vector<afm_skeleton_t> out_;
};

void store(const std::vector<afm_skeleton_t> &got, const char *file, afm_skeleton_t *out, int max, int *count) {
    if (got.size() > static_cast<size_t>(max))
        afm::fail(AFM_ERANGE, "%s: holds %zu templates, more than the %d asked for", file ? file : "<text>",
                  got.size(), max);
    std::copy(got.begin(), got.end(), out);
    *count = static_cast<int>(got.size());
}

void check_args(const afm_skeleton_t *out, int max, int *count) {
    if (!count || max < 0 || (max > 0 && !out))
        afm::fail(AFM_EINVAL, "afm_skeleton_load: need count, max >= 0 and out when max > 0");
}

// Shortest text that reads back as the same float (std::to_chars does not
// depend on the locale, unlike printf).
std::string float_text(float v) {
    char buf[64];
    auto r = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, r.ptr);
}

std::string render(const afm_skeleton_t *t, int count) {
    std::string s = "# afm skeleton templates v1 (format: docs/skeletons.md)\n";
    s += "# Template frame: metres, z up, torso at the origin, facing +x, the person's left +y.\n";
    for (int i = 0; i < count; ++i) {
        s += afm::format("template %s\ntorso_height %s\n", t[i].name, float_text(t[i].torso_height).c_str());
        for (int j = 0; j < AFM_JOINT_COUNT; ++j)
            s += afm::format("joint %s %s %s %s\n", afm_joint_name(j), float_text(t[i].joints[j][0]).c_str(),
                             float_text(t[i].joints[j][1]).c_str(), float_text(t[i].joints[j][2]).c_str());
        s += "end\n";
    }
    return s;
}

void check_for_save(const afm_skeleton_t *t, int count) {
    for (int i = 0; i < count; ++i) {
        if (std::memchr(t[i].name, '\0', sizeof t[i].name) == nullptr)
            afm::fail(AFM_EINVAL, "afm_skeleton_save: template %d: name is not NUL-terminated", i);
        std::string problem = name_problem(t[i].name);
        if (!problem.empty())
            afm::fail(AFM_EINVAL, "afm_skeleton_save: template %d: %s", i, problem.c_str());
        for (int k = 0; k < i; ++k)
            if (std::strcmp(t[k].name, t[i].name) == 0)
                afm::fail(AFM_EINVAL, "afm_skeleton_save: template name '%s' given twice", t[i].name);
        if (!std::isfinite(t[i].torso_height))
            afm::fail(AFM_EINVAL, "afm_skeleton_save: template '%s': torso_height is not finite", t[i].name);
        for (int j = 0; j < AFM_JOINT_COUNT; ++j)
            for (int c = 0; c < 3; ++c) {
                float v = t[i].joints[j][c];
                if (!std::isfinite(v))
                    afm::fail(AFM_EINVAL, "afm_skeleton_save: template '%s': joint '%s' is not finite", t[i].name,
                              afm_joint_name(j));
                if (j == AFM_JOINT_TORSO && std::fabs(v) > kTorsoTolerance)
                    afm::fail(AFM_EINVAL, "afm_skeleton_save: template '%s': torso is not at the origin", t[i].name);
            }
    }
}

} // namespace

extern "C" {

int afm_skeleton_parse(const char *text, size_t len, const char *name, afm_skeleton_t *out, int max, int *count) {
    return afm::guard([&] {
        check_args(out, max, count);
        if (!text && len > 0)
            afm::fail(AFM_EINVAL, "afm_skeleton_parse: text is NULL");
        store(Parser(text, len, name).run(), name, out, max, count);
    });
}

int afm_skeleton_load(const char *path, afm_skeleton_t *out, int max, int *count) {
    return afm::guard([&] {
        if (!path)
            afm::fail(AFM_EINVAL, "afm_skeleton_load: path is NULL");
        check_args(out, max, count);
        FILE *f = std::fopen(path, "rb");
        if (!f)
            afm::fail(AFM_EIO, "%s: cannot open: %s", path, std::strerror(errno));
        std::string text;
        char buf[65536];
        size_t got;
        while ((got = std::fread(buf, 1, sizeof buf, f)) > 0)
            text.append(buf, got);
        bool bad = std::ferror(f) != 0;
        int err = errno;
        std::fclose(f);
        if (bad)
            afm::fail(AFM_EIO, "%s: cannot read: %s", path, std::strerror(err));
        store(Parser(text.data(), text.size(), path).run(), path, out, max, count);
    });
}

int afm_skeleton_save(const char *path, const afm_skeleton_t *t, int count) {
    return afm::guard([&] {
        if (!path || count < 0 || (count > 0 && !t))
            afm::fail(AFM_EINVAL, "afm_skeleton_save: need a path, count >= 0 and templates when count > 0");
        check_for_save(t, count);
        afm::io::write_file_atomic(path, render(t, count));
    });
}

} // extern "C"
