// afm-sim nav --picture: one task's paths drawn over the office.
#include "nav.h"

#include "afm/render.h"
#include "../common/cli.h"

namespace afm_sim {

using afm_tools::die_detail;

bool avoidable(const double s[2], const double g[2], const std::vector<afm_map_skeleton_t> &people) {
    afm_nav_measure_params_t mp;
    afm_nav_measure_params_default(&mp);
    for (const afm_map_skeleton_t &k : people)
        if (std::hypot(s[0] - k.x, s[1] - k.y) <= mp.personal_radius ||
            std::hypot(g[0] - k.x, g[1] - k.y) <= mp.personal_radius)
            return false;
    return true;
}

void Drawn::add(const afm_path_t &p, const std::string &label, unsigned char r, unsigned char g, unsigned char b,
                int width) {
    lines.push_back(Line{std::vector<double>(p.xy, p.xy + 2 * p.n),
                         label + " (" + num(std::round(p.length * 100) / 100) + " m)", {r, g, b}, width});
}

void draw(const Options &o, const Office &of, const Drawn &d, const std::vector<afm_map_skeleton_t> &people) {
    std::vector<afm_render_line_t> lines;
    for (const Drawn::Line &l : d.lines)
        lines.push_back(afm_render_line_t{l.xy.data(), l.xy.size() / 2, {l.rgb[0], l.rgb[1], l.rgb[2]}, l.width,
                                          l.label.c_str()});
    const std::string title = "afm-sim nav, office " + std::to_string(of.seed);
    const std::string people_label = "people (" + std::to_string(people.size()) + ")";
    afm_render_overlay_t ov{};
    ov.title = title.c_str();
    ov.blocked = &of.obstacles.g;
    ov.blocked_label = "robot cannot stand";
    ov.heat = &of.social.g;
    ov.heat_lo = 0;
    ov.heat_hi = AFM_PLAN_SOCIAL_MAX;
    ov.heat_label = "eq. 7.1 g_S";
    ov.lines = lines.data();
    ov.n_lines = lines.size();
    ov.skeletons = people.data();
    ov.n_skeletons = people.size();
    ov.skeleton_affordance = o.affordance.c_str();
    ov.skeleton_label = people_label.c_str();
    ov.start = d.start;
    ov.goal = d.goal;
    afm_render_params_t rp;
    afm_render_params_default(&rp);
    if (afm_render_plan_png(of.scene.get(), &ov, &rp, o.picture.c_str()) != AFM_OK)
        die_detail(o.picture);
}

} // namespace afm_sim
