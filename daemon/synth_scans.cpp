// synth_scans (synth_scans.h).
#include "synth_scans.h"

#include <stdexcept>

namespace afmd {

std::vector<Scan> synth_scans(afm_synth_params_t p, size_t most, double max_range) {
    p.keep_stop_scans = 1;
    afm_synth_room_t *room = afm_synth_room_create(&p);
    if (!room)
        throw std::runtime_error(std::string("synth: ") + afm_error_detail());
    size_t stops = 0;
    afm_synth_room_camera_path(room, &stops);
    std::vector<Scan> out;
    for (size_t i = 0; i < stops && out.size() < most; ++i) {
        afm_cloud_t *c = nullptr;
        if (afm_synth_room_stop_scan(room, i, &c) != AFM_OK)
            continue;
        Scan s;
        afm_cloud_sensor_origin(c, s.origin);
        s.xyz.assign(afm_cloud_points(c), afm_cloud_points(c) + 3 * afm_cloud_size(c));
        s.max_range = max_range > 0 ? max_range : p.range_max + 0.5;
        out.push_back(std::move(s));
        afm_cloud_destroy(c);
    }
    afm_synth_room_destroy(room);
    return out;
}

} // namespace afmd
