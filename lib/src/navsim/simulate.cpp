// A run of Alg. 3 (thesis §7.4.3, experiment 3 of §7.5) among seated people:
// the robot walks its path cell by cell, and each time a person it has not
// seen comes within the detector's range, it has the navigator raise the
// cost there and replan.
#include "afm/navsim.h"

#include "common/internal.h"

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <vector>

namespace {

struct PathOwner {
    afm_path_t p{};
    ~PathOwner() { afm_path_free(&p); }
};

} // namespace

extern "C" int afm_navigator_simulate(afm_navigator_t *nav, const double start[2], const double goal[2],
                                      const afm_map_skeleton_t *people, size_t n, int reveal, afm_path_t *executed,
                                      int *mode, size_t *detections) {
    return afm::guard([&] {
        if (!nav || !start || !goal || !executed || !mode || (n > 0 && !people))
            afm::fail(AFM_EINVAL, "afm_navigator_simulate: NULL argument");
        if (reveal != AFM_NAV_REVEAL_ROBOT && reveal != AFM_NAV_REVEAL_PERSON)
            afm::fail(AFM_EINVAL, "afm_navigator_simulate: reveal = %d, expected AFM_NAV_REVEAL_ROBOT or _PERSON",
                      reveal);
        for (size_t k = 0; k < n; ++k)
            if (!std::isfinite(people[k].x) || !std::isfinite(people[k].y))
                afm::fail(AFM_EINVAL, "afm_navigator_simulate: person %zu is not at a finite position", k);
        afm_navigator_params_t np;
        afm_navigator_get_params(nav, &np);
        const double r2 = np.sensor_range * np.sensor_range;
        int m = 0;
        PathOwner path;
        int rc = afm_navigator_start(nav, start, goal, &m, &path.p, nullptr, nullptr);
        if (rc != AFM_OK)
            afm::fail(rc, "%s", afm_error_detail());
        std::vector<double> walked(path.p.xy, path.p.xy + 2);
        size_t replans = 0;
        if (m == AFM_NAV_GPMD) {
            walked.assign(path.p.xy, path.p.xy + 2 * path.p.n);
        } else {
            std::vector<bool> seen(n, false);
            size_t i = 0; // the robot stands at path point i
            for (;;) {
                const double *here = &path.p.xy[2 * i];
                std::vector<size_t> now;
                for (size_t k = 0; k < n; ++k) {
                    const double dx = people[k].x - here[0], dy = people[k].y - here[1];
                    if (!seen[k] && dx * dx + dy * dy <= r2) {
                        seen[k] = true;
                        now.push_back(k);
                    }
                }
                if (!now.empty()) {
                    const double robot[2] = {here[0], here[1]};
                    PathOwner next;
                    // One replan per person when the cost goes round each
                    // of them; the last path is the one to follow.
                    const size_t calls = reveal == AFM_NAV_REVEAL_PERSON ? now.size() : 1;
                    for (size_t c = 0; c < calls; ++c) {
                        const double centre[2] = {people[now[c]].x, people[now[c]].y};
                        afm_path_free(&next.p);
                        rc = afm_navigator_detect(nav, robot, reveal == AFM_NAV_REVEAL_PERSON ? centre : nullptr,
                                                  &next.p);
                        if (rc != AFM_OK)
                            afm::fail(rc, "%s", afm_error_detail());
                    }
                    std::swap(path.p, next.p);
                    i = 0; // the new path starts where the robot stands
                    ++replans;
                    continue;
                }
                if (i + 1 >= path.p.n)
                    break;
                ++i;
                walked.push_back(path.p.xy[2 * i]);
                walked.push_back(path.p.xy[2 * i + 1]);
            }
        }
        afm_path_t out{};
        out.n = walked.size() / 2;
        out.xy = static_cast<double *>(std::malloc(walked.size() * sizeof(double)));
        if (!out.xy)
            throw std::bad_alloc();
        std::memcpy(out.xy, walked.data(), walked.size() * sizeof(double));
        for (size_t j = 1; j < out.n; ++j)
            out.length += std::hypot(out.xy[2 * j] - out.xy[2 * j - 2], out.xy[2 * j + 1] - out.xy[2 * j - 1]);
        *executed = out;
        *mode = m;
        if (detections)
            *detections = replans;
    });
}
