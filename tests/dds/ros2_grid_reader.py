#!/usr/bin/env python3
"""An outside DDS peer for afmd's grids: pip's cyclonedds (not built from
afm's IDL), with the types written as ROS 2's rosidl_generator_dds_idl
writes nav_msgs/msg/OccupancyGrid (module nav_msgs::msg::dds_, fields with
a trailing '_'), and the QoS of a ROS 2 map subscriber (reliable,
transient local, keep last 1, XCDR1).

  ros2_grid_reader.py --domain D --topic rt/afm/sitting_working --timeout S

Prints one line per grid received ("grid WxH res R frame F cells N") and
exits 0 after the first, 1 when none arrived in time, 77 when cyclonedds
is not importable.
"""
import argparse
import sys
import time
from dataclasses import dataclass

try:
    from cyclonedds.core import Qos, Policy
    from cyclonedds.domain import DomainParticipant
    from cyclonedds.topic import Topic
    from cyclonedds.sub import DataReader
    from cyclonedds.util import duration
    from cyclonedds.idl import IdlStruct
    from cyclonedds.idl.types import int8, int32, uint32, float32, float64, sequence
    import cyclonedds.idl.annotations as annotate
except ImportError as e:  # the test skips
    print("cyclonedds not importable: %s" % e)
    sys.exit(77)


@dataclass
@annotate.final
class Time_(IdlStruct, typename="builtin_interfaces::msg::dds_::Time_"):
    sec_: int32
    nanosec_: uint32


@dataclass
@annotate.final
class Header_(IdlStruct, typename="std_msgs::msg::dds_::Header_"):
    stamp_: Time_
    frame_id_: str


@dataclass
@annotate.final
class Point_(IdlStruct, typename="geometry_msgs::msg::dds_::Point_"):
    x_: float64
    y_: float64
    z_: float64


@dataclass
@annotate.final
class Quaternion_(IdlStruct, typename="geometry_msgs::msg::dds_::Quaternion_"):
    x_: float64
    y_: float64
    z_: float64
    w_: float64


@dataclass
@annotate.final
class Pose_(IdlStruct, typename="geometry_msgs::msg::dds_::Pose_"):
    position_: Point_
    orientation_: Quaternion_


@dataclass
@annotate.final
class MapMetaData_(IdlStruct, typename="nav_msgs::msg::dds_::MapMetaData_"):
    map_load_time_: Time_
    resolution_: float32
    width_: uint32
    height_: uint32
    origin_: Pose_


@dataclass
@annotate.final
class OccupancyGrid_(IdlStruct, typename="nav_msgs::msg::dds_::OccupancyGrid_"):
    header_: Header_
    info_: MapMetaData_
    data_: sequence[int8]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--domain", type=int, default=0)
    ap.add_argument("--topic", default="rt/afm/sitting_working")
    ap.add_argument("--timeout", type=float, default=30)
    a = ap.parse_args()
    qos = Qos(Policy.Reliability.Reliable(max_blocking_time=duration(milliseconds=100)), Policy.Durability.TransientLocal,
              Policy.History.KeepLast(1), Policy.DataRepresentation(use_cdrv0_representation=True))
    dp = DomainParticipant(a.domain)
    reader = DataReader(dp, Topic(dp, a.topic, OccupancyGrid_, qos=qos), qos=qos)
    end = time.time() + a.timeout
    while time.time() < end:
        for g in reader.take(N=8):
            print("grid %dx%d res %.3f frame %s cells %d" % (g.info_.width_, g.info_.height_, g.info_.resolution_,
                                                              g.header_.frame_id_, len(g.data_)))
            sys.stdout.flush()
            return 0
        time.sleep(0.05)
    print("no grid on %s within %.0f s" % (a.topic, a.timeout))
    return 1


if __name__ == "__main__":
    sys.exit(main())
