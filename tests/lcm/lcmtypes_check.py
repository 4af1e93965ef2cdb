"""The Python binding of the afm LCM types against the C++ one.

    PYTHONPATH=$BUILD/lcmtypes/python python3 tests/lcm/lcmtypes_check.py SAMPLES_DIR

SAMPLES_DIR holds the encodings written by afm-lcmtypes-samples (the values
of tests/lcm/lcmtypes_samples.h). Each is decoded with the Python binding,
checked field by field where it matters, and re-encoded: the bytes must be
the C++ binding's exactly. Then, when the `lcm` module is importable
(`pip install lcm`; the product never needs it), one plan_request_t is
published and received over memq://. Prints one line per check and exits 1
on the first failure. Run by tests/cli/test_lcmtypes.sh.
"""
import math
import os
import sys

import afm

UTIME0 = 1700000000000000
TYPES = ["scan_t", "affordance_grid_t", "skeleton_map_t", "plan_request_t", "plan_reply_t",
         "search_request_t", "search_reply_t", "human_detection_t", "status_t", "obstacle_grid_t"]


def fail(msg):
    print("FAIL " + msg)
    sys.exit(1)


def expect(cond, msg):
    if not cond:
        fail(msg)


def check_fields(name, m):
    """Spot checks of values set in lcmtypes_samples.h (arrays decode as tuples)."""
    if name == "scan_t":
        expect(m.frame == "map", "scan_t.frame")
        expect(list(m.sensor_position) == [1.5, -2.25, 1.2], "scan_t.sensor_position %r" % (m.sensor_position,))
        expect(m.npoints == 5 and len(m.x) == len(m.y) == len(m.z) == 5, "scan_t points")
        expect(m.x[4] == 2.0 and m.y[4] == -1.0, "scan_t.x/y[4]")
        expect(m.nnormals == 5 and list(m.normal_z) == [1.0] * 5, "scan_t normals")
    elif name == "affordance_grid_t":
        expect((m.ny, m.nx) == (3, 4), "grid dims %r" % ((m.ny, m.nx),))
        expect(len(m.likelihood) == 3 and all(len(r) == 4 for r in m.likelihood), "grid rows")
        expect(m.likelihood[0][0] == afm.affordance_grid_t.LIKELIHOOD_NONE, "grid [0][0] is NONE")
        expect(m.likelihood[2][3] == 2003 and m.theta[1][3] == 301, "grid layout [iy][ix]")
        expect(m.affordance == "sitting-working" and m.resolution == 0.1, "grid header")
    elif name == "skeleton_map_t":
        expect(list(m.affordances) == ["sitting-relaxing", "sitting-working", "standing-working"], "skeleton names")
        expect(m.nskeletons == 3 and list(m.affordance) == [1, 1, 2] and list(m.collides) == [0, 1, 0], "skeletons")
    elif name == "plan_request_t":
        expect(m.request_id == 0x1234567800000001, "plan_request_t.request_id")
        expect((m.goal_x, m.goal_y) == (8.5, -3.125), "plan_request_t goal")
        expect(m.strategy == afm.plan_request_t.STRATEGY_AUTO and list(m.affordances) == ["sitting-working"], "plan_request_t")
    elif name == "plan_reply_t":
        expect(m.status == afm.plan_reply_t.STATUS_OK, "plan_reply_t.status")
        expect(m.message == "ok: chose the minimum-distraction path", "plan_reply_t.message %r" % m.message)
        expect(m.npoints == 4 and len(m.path_x) == 4, "plan_reply_t path")
    elif name == "search_reply_t":
        expect(m.status == afm.search_reply_t.STATUS_UNKNOWN_OBJECT == 13, "search_reply_t.status")
        expect(m.ntour == 1 and list(m.tour) == [1], "search_reply_t.tour")
    elif name == "human_detection_t":
        expect(m.request_id == 43 and m.npersons == 2, "human_detection_t")
        expect(m.person_heading[0] == 1.5 and math.isnan(m.person_heading[1]), "human_detection_t headings")
    elif name == "status_t":
        expect(m.state == afm.status_t.STATE_READY and m.scans_dropped == 2, "status_t counters")
        expect(m.last_error == "map update: out of memory", "status_t.last_error")
    elif name == "obstacle_grid_t":
        expect((m.ny, m.nx) == (3, 4) and (m.band_min, m.band_max) == (0.05, 1.5), "obstacle_grid_t header")
        expect(m.cells[0][0] == afm.obstacle_grid_t.BLOCKED and m.cells[0][1] == afm.obstacle_grid_t.FREE,
               "obstacle_grid_t cells")
        expect(list(m.cells[2]) == [1, 1, 1, 1], "obstacle_grid_t layout [iy][ix]")


def main():
    samples = sys.argv[1]
    for name in TYPES:
        cls = getattr(afm, name)
        with open(os.path.join(samples, "afm.%s.bin" % name), "rb") as f:
            data = f.read()
        expect(data[:8] == cls._get_packed_fingerprint(), name + ": fingerprint differs from C++")
        m = cls.decode(data)
        expect(m.utime == UTIME0 + TYPES.index(name), name + ": utime %d" % m.utime)
        check_fields(name, m)
        expect(m.encode() == data, name + ": Python re-encoding differs from C++")
        print("ok " + name)

    try:
        import lcm
    except ImportError:
        print("python lcm module absent (pip install lcm): memq:// round trip skipped")
        return
    lc = lcm.LCM("memq://")
    got = []
    lc.subscribe("AFM_PLAN_REQUEST", lambda ch, data: got.append(afm.plan_request_t.decode(data)))
    req = afm.plan_request_t()
    req.utime = UTIME0
    req.request_id = 7
    req.frame = "map"
    req.goal_x, req.goal_y = 3.0, 4.0
    req.strategy = afm.plan_request_t.STRATEGY_SHORTEST
    req.affordances = ["sitting-working", "standing-working"]
    req.naffordances = len(req.affordances)
    req.w = -1.0
    lc.publish("AFM_PLAN_REQUEST", req.encode())
    expect(lc.handle_timeout(1000) > 0, "memq:// delivered nothing")
    expect(len(got) == 1, "memq:// delivered %d messages" % len(got))
    r = got[0]
    expect((r.request_id, r.goal_x, list(r.affordances), r.w) == (7, 3.0, req.affordances, -1.0), "memq:// round trip")
    print("ok memq:// publish/subscribe round trip (python lcm)")


if __name__ == "__main__":
    main()
