// The affordance grids for ROS 2: nav_msgs/msg/OccupancyGrid over Cyclone
// DDS, so that RViz2 and nav2 subscribe without a bridge. The wire contract
// (type, topics, QoS, the cells) is daemon/ros2/README.md; in short:
//
//   type    nav_msgs::msg::dds_::OccupancyGrid_ (daemon/ros2/occupancy_grid.idl,
//           the name and layout rmw_cyclonedds uses), XCDR1
//   topic   rt/afm/<affordance>, every character of the affordance name
//           other than A-Z, a-z, 0-9 and '_' written as '_' (ROS 2 names
//           cannot hold '-'): "sitting-working" -> rt/afm/sitting_working,
//           which ROS 2 lists as /afm/sitting_working
//   QoS     RELIABLE, TRANSIENT_LOCAL, KEEP_LAST(1): a late subscriber gets
//           the last grid of each affordance at once
//   cells   the likelihood in percent, round(100 · P), 0-100; -1 where no
//           pose was scored (LIKELIHOOD_NONE)
//
// Cyclone reads its configuration from CYCLONEDDS_URI (network interface,
// peers, multicast); afmd adds none of its own.
//
// Thread contract: one thread at a time (construction, publish and
// destruction may be on different threads, never at once).
#ifndef AFMD_DDS_H
#define AFMD_DDS_H

#include <lcmtypes/afm/affordance_grid_t.hpp>

#include <memory>
#include <string>

namespace afmd {

class DdsPublisher {
  public:
    // Joins DDS domain `domain` (0-232) as a new participant. Throws
    // std::runtime_error, naming Cyclone's reason, when it cannot.
    explicit DdsPublisher(int domain);
    // Leaves the domain: every writer goes, and with it the grids kept for
    // late subscribers.
    ~DdsPublisher();
    DdsPublisher(const DdsPublisher &) = delete;
    DdsPublisher &operator=(const DdsPublisher &) = delete;

    // Publishes g on topic_name(g.affordance); the topic and its writer are
    // made on the affordance's first grid. Throws std::invalid_argument when
    // g's likelihood is not ny rows of nx cells, std::runtime_error when the
    // writer cannot be made or the write fails (Cyclone's reason in the
    // text). Never blocks for long: with KEEP_LAST(1) a new grid replaces
    // the old one, and a write waits at most 100 ms for a slow reader.
    void publish(const afm::affordance_grid_t &g);

    // The DDS topic of an affordance's grids: "rt/afm/" + the name with
    // every character other than A-Z, a-z, 0-9 and '_' as '_'.
    static std::string topic_name(const std::string &affordance);

    // One cell: likelihood (LIKELIHOOD_SCALE = 10000 is P = 1) in percent,
    // rounded half up and clamped to 0-100; -1 for any negative value
    // (LIKELIHOOD_NONE).
    static int8_t occupancy(int16_t likelihood);

  private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

} // namespace afmd

#endif
