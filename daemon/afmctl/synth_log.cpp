// afmctl synth-log: a log of the scans a robot walking through a synthetic
// room would stream to afmd (afm-synth's camera stops, each stop's returns
// with the stop as sensor origin), as an LCM log for lcm-logplayer or
// afmd's file:// provider.
#include "commands.h"

#include "afm/afm.h"

#include <lcm/lcm-cpp.hpp>
#include <lcmtypes/afm/scan_t.hpp>

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

namespace afmctl {

int synth_log(const Options &o) {
    afm_synth_params_t p;
    afm_synth_params_default(&p);
    if (afm_room_kind_from_name(o.kind.c_str(), reinterpret_cast<afm_room_kind_t *>(&p.kind)) != AFM_OK) {
        std::fprintf(stderr, "afmctl: synth-log: unknown room kind '%s'\n", o.kind.c_str());
        return 2;
    }
    p.seed = o.seed;
    p.keep_stop_scans = 1;
    p.voxel = o.voxel; // each stop's returns thinned to one point per voxel
    if (o.size > 0)
        p.room_min = p.room_max = o.size;
    std::unique_ptr<afm_synth_room_t, void (*)(afm_synth_room_t *)> room(afm_synth_room_create(&p),
                                                                         afm_synth_room_destroy);
    if (!room) {
        std::fprintf(stderr, "afmctl: synth-log: %s\n", afm_error_detail());
        return 1;
    }
    size_t stops = 0;
    afm_synth_room_camera_path(room.get(), &stops);
    if (o.max_stops > 0 && static_cast<size_t>(o.max_stops) < stops)
        stops = static_cast<size_t>(o.max_stops);
    lcm::LogFile log(o.out, "w");
    if (!log.good()) {
        std::fprintf(stderr, "afmctl: synth-log: %s: cannot write the log\n", o.out.c_str());
        return 1;
    }
    const int64_t t0 = 1700000000000000; // a fixed start: the log is reproducible byte for byte
    size_t written = 0, points = 0;
    for (size_t i = 0; i < stops; ++i) {
        afm_cloud_t *c = nullptr;
        if (afm_synth_room_stop_scan(room.get(), i, &c) != AFM_OK)
            continue; // a stop that saw nothing
        afm::scan_t m;
        m.utime = t0 + static_cast<int64_t>(i) * static_cast<int64_t>(o.period * 1e6);
        m.frame = o.frame;
        double origin[3];
        afm_cloud_sensor_origin(c, origin);
        for (int k = 0; k < 3; ++k)
            m.sensor_position[k] = origin[k];
        m.sensor_orientation[0] = 1; // w x y z: the points are already in the map frame
        m.sensor_orientation[1] = m.sensor_orientation[2] = m.sensor_orientation[3] = 0;
        m.max_range = static_cast<float>(p.range_max + 0.5);
        const size_t n = afm_cloud_size(c);
        const float *xyz = afm_cloud_points(c);
        m.npoints = static_cast<int32_t>(n);
        m.x.resize(n);
        m.y.resize(n);
        m.z.resize(n);
        for (size_t k = 0; k < n; ++k) {
            m.x[k] = xyz[3 * k];
            m.y[k] = xyz[3 * k + 1];
            m.z[k] = xyz[3 * k + 2];
        }
        m.nnormals = 0;
        afm_cloud_destroy(c);
        std::vector<uint8_t> buf(static_cast<size_t>(m.getEncodedSize()));
        m.encode(buf.data(), 0, static_cast<int>(buf.size()));
        lcm::LogEvent e;
        e.eventnum = static_cast<int64_t>(written);
        e.timestamp = m.utime;
        e.channel = o.prefix + "SCAN";
        e.datalen = static_cast<int32_t>(buf.size());
        e.data = buf.data();
        if (log.writeEvent(&e) != 0) {
            std::fprintf(stderr, "afmctl: synth-log: %s: write failed\n", o.out.c_str());
            return 1;
        }
        ++written;
        points += n;
    }
    if (!o.quiet) {
        std::printf("wrote %s: %zu scans, %zu points, of a %s (seed %llu)\n", o.out.c_str(), written, points,
                    o.kind.c_str(), static_cast<unsigned long long>(o.seed));
        // Where the robot stood: free floor, for plan and search requests.
        const double *path = afm_synth_room_camera_path(room.get(), nullptr);
        std::printf("camera stops:");
        for (size_t i = 0; i < stops; ++i)
            std::printf(" %.2f,%.2f", path[3 * i], path[3 * i + 1]);
        std::printf("\n");
    }
    return written ? 0 : 1;
}

} // namespace afmctl
