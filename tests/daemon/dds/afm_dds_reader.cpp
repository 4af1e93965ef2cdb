// afm-dds-reader: subscribes to one of afmd's ROS 2 grid topics the way a
// ROS 2 node does (nav_msgs::msg::dds_::OccupancyGrid_, RELIABLE,
// TRANSIENT_LOCAL, KEEP_LAST(1), XCDR1 only), waits for a sample and prints
// it. It checks the bytes on the wire against ROS 2's layout with a decoder
// of its own (plain CDR as rmw_cyclonedds reads it), independent of the
// IDL, and fails when they differ from what idlc's decoder makes of them,
// or when the grid breaks OccupancyGrid's rules (width · height cells, each
// -1 or 0-100).
// tests/cli/test_afmd_dds.sh runs it against afm-dds-writer.
#include <occupancy_grid.h>

#include <dds/dds.h>
#include <dds/ddsi/ddsi_serdata.h>

#include <cerrno>
#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

namespace {

void usage(FILE *f) {
    std::fprintf(f,
                 "usage: afm-dds-reader [options]\n"
                 "\n"
                 "Joins a DDS domain, subscribes to an OccupancyGrid topic as a ROS 2 node\n"
                 "would, waits for a sample and prints it. Cyclone's configuration comes from\n"
                 "CYCLONEDDS_URI.\n"
                 "\n"
                 "options:\n"
                 "  --domain N        DDS domain, 0-232 (default 0)\n"
                 "  --topic T         DDS topic (default rt/afm/sitting_working)\n"
                 "  --timeout-ms N    wait at most N ms for the first sample (default 5000)\n"
                 "  --linger-ms N     then keep taking samples for N ms and count them\n"
                 "                    (default 0)\n"
                 "  --max-cells N     print the cells row by row when there are at most N\n"
                 "                    (default 400)\n"
                 "  -h, --help        this text\n"
                 "\n"
                 "Prints \"key value\" lines for the last sample taken and \"samples N\".\n"
                 "Exit status: 0 a sample came, in ROS 2's layout, with width x height cells\n"
                 "each -1 or 0-100; 1 none came, or it is wrong; 2 bad options; 77 DDS cannot\n"
                 "start here.\n");
}

bool parse_long(const char *s, long min, long max, long *out) {
    char *end = nullptr;
    errno = 0;
    const long v = std::strtol(s, &end, 10);
    if (errno != 0 || end == s || *end != '\0' || v < min || v > max)
        return false;
    *out = v;
    return true;
}

// ROS 2's nav_msgs/msg/OccupancyGrid as plain C++ values.
struct Grid {
    int32_t sec = 0;
    uint32_t nanosec = 0;
    std::string frame_id;
    int32_t load_sec = 0;
    uint32_t load_nanosec = 0;
    float resolution = 0;
    uint32_t width = 0, height = 0;
    double pos[3] = {0, 0, 0};
    double quat[4] = {0, 0, 0, 0};
    std::vector<int8_t> data;
};

// Plain CDR (XCDR1) as ROS 2's rmw_cyclonedds writes it: little- or
// big-endian by the encapsulation header, each primitive aligned to its
// size (8 for float64) counted from the end of the 4-byte header, strings
// as uint32 length with the NUL and the bytes, sequences as uint32 count
// and the elements.
class Cdr {
  public:
    Cdr(const unsigned char *p, size_t n, bool le) : p_(p), n_(n), le_(le) {}
    bool ok() const { return ok_; }
    size_t pos() const { return pos_; }

    uint32_t u32() {
        unsigned char b[4];
        if (!take(4, b))
            return 0;
        return le_ ? uint32_t(b[0]) | uint32_t(b[1]) << 8 | uint32_t(b[2]) << 16 | uint32_t(b[3]) << 24
                   : uint32_t(b[3]) | uint32_t(b[2]) << 8 | uint32_t(b[1]) << 16 | uint32_t(b[0]) << 24;
    }
    int32_t i32() {
        const uint32_t u = u32();
        int32_t v;
        std::memcpy(&v, &u, 4);
        return v;
    }
    float f32() {
        const uint32_t u = u32();
        float v;
        std::memcpy(&v, &u, 4);
        return v;
    }
    double f64() {
        unsigned char b[8];
        if (!take(8, b))
            return 0;
        uint64_t u = 0;
        for (int i = 0; i < 8; ++i)
            u |= uint64_t(b[le_ ? i : 7 - i]) << (8 * i);
        double v;
        std::memcpy(&v, &u, 8);
        return v;
    }
    std::string str() {
        const uint32_t len = u32();
        if (!ok_ || len == 0 || len > n_ - pos_) {
            ok_ = false;
            return "";
        }
        std::string s(reinterpret_cast<const char *>(p_ + pos_), len - 1);
        if (p_[pos_ + len - 1] != '\0')
            ok_ = false;
        pos_ += len;
        return s;
    }
    std::vector<int8_t> seq_i8() {
        const uint32_t count = u32();
        if (!ok_ || count > n_ - pos_) {
            ok_ = false;
            return {};
        }
        std::vector<int8_t> v(count);
        if (count)
            std::memcpy(v.data(), p_ + pos_, count);
        pos_ += count;
        return v;
    }

  private:
    bool take(size_t size, unsigned char *out) {
        const size_t at = (pos_ + size - 1) / size * size;
        if (!ok_ || at > n_ || n_ - at < size) {
            ok_ = false;
            return false;
        }
        std::memcpy(out, p_ + at, size);
        pos_ = at + size;
        return true;
    }
    const unsigned char *p_;
    size_t n_, pos_ = 0;
    bool le_, ok_ = true;
};

// The ROS 2 layout, field by field (std_msgs/Header, nav_msgs/MapMetaData,
// int8[] data).
bool decode_ros2(const unsigned char *p, size_t n, bool le, Grid &g, size_t *used) {
    Cdr c(p, n, le);
    g.sec = c.i32();
    g.nanosec = c.u32();
    g.frame_id = c.str();
    g.load_sec = c.i32();
    g.load_nanosec = c.u32();
    g.resolution = c.f32();
    g.width = c.u32();
    g.height = c.u32();
    for (double &v : g.pos)
        v = c.f64();
    for (double &v : g.quat)
        v = c.f64();
    g.data = c.seq_i8();
    *used = c.pos();
    return c.ok();
}

Grid from_idlc(const nav_msgs_msg_dds__OccupancyGrid_ &m) {
    Grid g;
    g.sec = m.header_.stamp_.sec_;
    g.nanosec = m.header_.stamp_.nanosec_;
    g.frame_id = m.header_.frame_id_ ? m.header_.frame_id_ : "";
    g.load_sec = m.info_.map_load_time_.sec_;
    g.load_nanosec = m.info_.map_load_time_.nanosec_;
    g.resolution = m.info_.resolution_;
    g.width = m.info_.width_;
    g.height = m.info_.height_;
    const auto &o = m.info_.origin_;
    g.pos[0] = o.position_.x_;
    g.pos[1] = o.position_.y_;
    g.pos[2] = o.position_.z_;
    g.quat[0] = o.orientation_.x_;
    g.quat[1] = o.orientation_.y_;
    g.quat[2] = o.orientation_.z_;
    g.quat[3] = o.orientation_.w_;
    g.data.assign(m.data_._buffer, m.data_._buffer + m.data_._length);
    return g;
}

bool same(const Grid &a, const Grid &b) {
    return a.sec == b.sec && a.nanosec == b.nanosec && a.frame_id == b.frame_id && a.load_sec == b.load_sec &&
           a.load_nanosec == b.load_nanosec && std::memcmp(&a.resolution, &b.resolution, sizeof a.resolution) == 0 &&
           a.width == b.width && a.height == b.height && std::memcmp(a.pos, b.pos, sizeof a.pos) == 0 &&
           std::memcmp(a.quat, b.quat, sizeof a.quat) == 0 && a.data == b.data;
}

uint32_t fnv1a(const std::vector<int8_t> &v) {
    uint32_t h = 2166136261u;
    for (int8_t c : v) {
        h ^= static_cast<uint8_t>(c);
        h *= 16777619u;
    }
    return h;
}

struct Sample {
    Grid grid;
    unsigned encoding = 0;
    size_t bytes = 0;
};

// One serialized sample: its encapsulation, the ROS 2 decoding of its bytes,
// and idlc's decoding of the same bytes, which must agree.
bool check(struct ddsi_serdata *sd, Sample &out, std::string &why) {
    const uint32_t size = ddsi_serdata_size(sd);
    std::vector<unsigned char> buf(size);
    ddsi_serdata_to_ser(sd, 0, size, buf.data());
    out.bytes = size;
    if (size < 4) {
        why = "sample shorter than its encapsulation header";
        return false;
    }
    out.encoding = unsigned(buf[0]) << 8 | buf[1];
    // 0x0000 CDR_BE, 0x0001 CDR_LE: XCDR1 of a final type. XCDR2 would be
    // 0x0006/0x0007 (CDR2), 0x0008/0x0009 (D_CDR2) or 0x000a/0x000b.
    if (out.encoding != 0x0000 && out.encoding != 0x0001) {
        char b[96];
        std::snprintf(b, sizeof b, "encapsulation 0x%04x is not XCDR1 (CDR_BE 0x0000 or CDR_LE 0x0001)",
                      out.encoding);
        why = b;
        return false;
    }
    size_t used = 0;
    Grid wire;
    if (!decode_ros2(buf.data() + 4, size - 4, out.encoding == 0x0001, wire, &used)) {
        why = "the bytes do not decode as ROS 2's nav_msgs/msg/OccupancyGrid";
        return false;
    }
    // XCDR1 may pad the end to a multiple of 4.
    if (size - 4 - used > 3) {
        why = std::to_string(size - 4 - used) + " bytes left after the ROS 2 OccupancyGrid";
        return false;
    }
    nav_msgs_msg_dds__OccupancyGrid_ m;
    std::memset(&m, 0, sizeof m);
    if (!ddsi_serdata_to_sample(sd, &m, nullptr, nullptr)) {
        why = "idlc's decoder refused the sample";
        return false;
    }
    const Grid typed = from_idlc(m);
    dds_sample_free(&m, &nav_msgs_msg_dds__OccupancyGrid__desc, DDS_FREE_CONTENTS);
    if (!same(wire, typed)) {
        why = "ROS 2's layout and idlc's decoder read the sample differently";
        return false;
    }
    if (uint64_t(wire.width) * wire.height != wire.data.size()) {
        why = "width x height is not the number of cells";
        return false;
    }
    for (int8_t c : wire.data)
        if (c < -1 || c > 100) {
            why = "a cell outside -1..100: " + std::to_string(int(c));
            return false;
        }
    out.grid = wire;
    return true;
}

void print(const std::string &topic, const Sample &s, long samples, long max_cells) {
    const Grid &g = s.grid;
    std::printf("topic %s\n", topic.c_str());
    std::printf("type %s\n", nav_msgs_msg_dds__OccupancyGrid__desc.m_typename);
    std::printf("encoding 0x%04x %s\n", s.encoding, s.encoding == 1 ? "XCDR1 little-endian" : "XCDR1 big-endian");
    std::printf("bytes %zu\n", s.bytes);
    std::printf("stamp %" PRId32 ".%09" PRIu32 "\n", g.sec, g.nanosec);
    std::printf("frame_id %s\n", g.frame_id.c_str());
    std::printf("map_load_time %" PRId32 ".%09" PRIu32 "\n", g.load_sec, g.load_nanosec);
    std::printf("resolution %.9g\n", double(g.resolution));
    std::printf("width %" PRIu32 "\n", g.width);
    std::printf("height %" PRIu32 "\n", g.height);
    std::printf("origin %.17g %.17g %.17g\n", g.pos[0], g.pos[1], g.pos[2]);
    std::printf("orientation %.17g %.17g %.17g %.17g\n", g.quat[0], g.quat[1], g.quat[2], g.quat[3]);
    std::printf("cells %zu\n", g.data.size());
    std::printf("fnv1a 0x%08" PRIx32 "\n", fnv1a(g.data));
    if (long(g.data.size()) <= max_cells) {
        for (uint32_t y = 0; y < g.height; ++y) {
            std::printf("row %" PRIu32 ":", y);
            for (uint32_t x = 0; x < g.width; ++x)
                std::printf(" %d", int(g.data[size_t(y) * g.width + x]));
            std::printf("\n");
        }
    }
    std::printf("samples %ld\n", samples);
}

} // namespace

int main(int argc, char **argv) {
    long domain = 0, timeout_ms = 5000, linger_ms = 0, max_cells = 400;
    std::string topic = "rt/afm/sitting_working";
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "-h" || a == "--help") {
            usage(stdout);
            return 0;
        }
        const bool has = i + 1 < argc;
        if (a == "--domain" && has && parse_long(argv[i + 1], 0, 232, &domain)) ++i;
        else if (a == "--topic" && has && argv[i + 1][0] != '\0') topic = argv[++i];
        else if (a == "--timeout-ms" && has && parse_long(argv[i + 1], 0, 3600000, &timeout_ms)) ++i;
        else if (a == "--linger-ms" && has && parse_long(argv[i + 1], 0, 3600000, &linger_ms)) ++i;
        else if (a == "--max-cells" && has && parse_long(argv[i + 1], 0, 1L << 30, &max_cells)) ++i;
        else {
            std::fprintf(stderr, "afm-dds-reader: bad option or value: %s\n", a.c_str());
            usage(stderr);
            return 2;
        }
    }

    const dds_entity_t participant = dds_create_participant(dds_domainid_t(domain), nullptr, nullptr);
    if (participant < 0) {
        std::printf("afm-dds-reader: DDS unavailable: cannot join domain %ld: %s\n", domain,
                    dds_strretcode(participant));
        return 77;
    }
    int rc = 1;
    dds_qos_t *q = dds_create_qos();
    dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
    dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
    dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
    // Only XCDR1: a writer offering XCDR2 would not match.
    const dds_data_representation_id_t rep = DDS_DATA_REPRESENTATION_XCDR1;
    dds_qset_data_representation(q, 1, &rep);
    const dds_entity_t t = dds_create_topic(participant, &nav_msgs_msg_dds__OccupancyGrid__desc, topic.c_str(), q, nullptr);
    const dds_entity_t reader = t < 0 ? t : dds_create_reader(participant, t, q, nullptr);
    dds_delete_qos(q);
    const dds_entity_t cond = reader < 0 ? reader : dds_create_readcondition(reader, DDS_ANY_STATE);
    const dds_entity_t ws = cond < 0 ? cond : dds_create_waitset(participant);
    if (ws < 0 || dds_waitset_attach(ws, cond, 0) < 0) {
        std::fprintf(stderr, "afm-dds-reader: cannot subscribe to %s: %s\n", topic.c_str(), dds_strretcode(ws));
        dds_delete(participant);
        return 1;
    }

    Sample last;
    long samples = 0;
    std::string why;
    bool bad = false;
    dds_time_t deadline = dds_time() + DDS_MSECS(timeout_ms);
    while (!bad) {
        const dds_time_t now = dds_time();
        if (now >= deadline)
            break;
        if (dds_waitset_wait(ws, nullptr, 0, deadline - now) <= 0)
            continue;
        struct ddsi_serdata *sd[16];
        dds_sample_info_t si[16];
        const dds_return_t n = dds_takecdr(reader, sd, 16, si, DDS_ANY_STATE);
        for (dds_return_t i = 0; i < n; ++i) {
            if (si[i].valid_data && !bad) {
                if (check(sd[i], last, why)) {
                    if (samples++ == 0)
                        deadline = dds_time() + DDS_MSECS(linger_ms);
                } else {
                    bad = true;
                }
            }
            ddsi_serdata_unref(sd[i]);
        }
    }
    if (bad) {
        std::printf("afm-dds-reader: %s: %s\n", topic.c_str(), why.c_str());
    } else if (samples == 0) {
        std::printf("afm-dds-reader: no sample on %s within %ld ms\n", topic.c_str(), timeout_ms);
    } else {
        print(topic, last, samples, max_cells);
        rc = 0;
    }
    std::fflush(stdout);
    dds_delete(participant);
    return rc;
}
