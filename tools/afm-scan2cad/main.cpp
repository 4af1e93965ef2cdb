// afm-scan2cad: region labels (thesis §3.3.2) for ScanNet scans, from
// either of two annotations. A labelled mesh with its Scan2CAD annotation:
// the annotation says where each chair is; the mesh says where its seat is,
// which way it faces (away from its backrest) and whether a table is within
// reach in front of it; chairs at the table get a sitting-working label.
// A cloud with per-point classes and object instances (--cloud): every
// chair, sofa, table, desk and counter is measured on its own points and
// the rule of docs/labels.md ("Labels from object annotations") labels all
// three affordances.
#include "objects.h"
#include "scan2cad.h"
#include "../common/cli.h"

#include <getopt.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

using afm_tools::usage_error;
using afm_tools::die;

namespace {

const char kUsage[] =
    "usage: afm-scan2cad [options]\n"
    "\n"
    "Derives afm region labels (docs/labels.md) for a ScanNet scene from its labelled\n"
    "mesh (per-vertex NYU40 ids: 2 floor, 5 chair, 7 table) and its Scan2CAD\n"
    "annotation. Each labelled chair sample goes to the nearest annotated chair; its\n"
    "seat is the dominant horizontal surface 0.30-0.60 m above the floor, its heading\n"
    "points from the backrest's centroid (samples 0.20 m above the seat) to the seat's.\n"
    "A chair whose heading meets the table top (the table's dominant horizontal\n"
    "surface 0.55-0.95 m above the floor) within 0.60 m of the seat centre gets a\n"
    "sitting-working label:\n"
    "  hips          the seat rectangle inset by 0.03 m, z [seat - 0.05, seat + 0.20]\n"
    "  feet          floor from 0.10 m under the seat's front edge to 0.70 m ahead of\n"
    "                it, 0.20 m wider than the seat, z [floor - 0.05, floor + 0.25]\n"
    "  work surface  the table top rectangle, z [top - 0.05, top + 0.30]\n"
    "Chairs turned away from the table get no label (docs/scannet.md says why).\n"
    "The Scan2CAD heading of each chair is reported beside the measured one, with\n"
    "the CAD axis that best matches the mesh over all chairs.\n"
    "\n"
    "With --cloud FILE instead, FILE is a cloud whose points carry an NYU40 class\n"
    "(`label`) and an object instance (`instance`), as ScanNet's detection data:\n"
    "each chair and sofa gets a seat (its lowest dense layer 0.30-0.90 m above the\n"
    "local floor; sofas up to 0.60 m) and a heading (away from its backrest), each\n"
    "table, desk and counter a top (its highest wide layer 0.35-1.25 m up). A seat\n"
    "within 0.60 m of a top 0.55-1.10 m high is sitting-working, facing the top\n"
    "however the chair is turned; under a top, between two tops, or a chair pulled\n"
    "back from one, it is a don't-care place; any other seat is sitting-relaxing.\n"
    "Tops 0.85-1.10 m high are standing-working along each edge. docs/labels.md has\n"
    "the whole rule.\n"
    "\n"
    "options:\n"
    "  -c, --cloud FILE       a cloud with per-point classes and instances (see above)\n"
    "  -m, --mesh FILE        labelled mesh (default ../shared/data/scannet-scene0470_00/\n"
    "                         scene0470_00_vh_clean_2.labels.ply)\n"
    "  -a, --annotation FILE  Scan2CAD annotation (default example_annotation.json\n"
    "                         beside the mesh)\n"
    "  -o, --out FILE         write the region labels here (JSON, docs/labels.md)\n"
    "      --scene NAME       scene name recorded in the labels (default: the mesh's or\n"
    "                         cloud's folder and file name, with .labels.ply -> .ply)\n"
    "  -r, --report           print what was measured and decided, on stdout\n"
    "  -l, --level            with --cloud: first rotate the cloud so that its floor is\n"
    "                         level (afm-label --level and afm-scene --level do the same;\n"
    "                         the labels are in the levelled frame)\n"
    "  -h, --help             show this help\n"
    "\n"
    "exit status: 0 on success, 1 when an input cannot be used, 2 on bad usage.\n";

using scan2cad::kPi;

// Offsets of the label regions, metres (see kUsage). The hips band reaches
// 5 cm below the seat top: the pose grid puts the torso at voxel-centre
// heights, and the CAD-60 template's hip joints then lie up to ~2 cm below a
// 0.53 m seat (docs/scannet.md). The feet region starts under the seat's
// front edge because a sitter's heels may be drawn in under it.
constexpr double kHipsInset = 0.03, kHipsBelow = 0.05, kHipsAbove = 0.20;
constexpr double kFeetUnder = 0.10, kFeetAhead = 0.70, kFeetWider = 0.20, kFeetBelow = 0.05, kFeetAbove = 0.25;
constexpr double kWorkBelow = 0.05, kWorkAbove = 0.30;

double deg(double rad) { return rad * 180 / kPi; }

std::string dir_of(const std::string &path) {
    const size_t k = path.find_last_of('/');
    return k == std::string::npos ? "." : path.substr(0, k);
}

// "…/scannet-scene0470_00/scene0470_00_vh_clean_2.labels.ply" ->
// "scannet-scene0470_00/scene0470_00_vh_clean_2.ply": the scan the labels
// belong to, independent of where the data directory is.
std::string default_scene(const std::string &mesh) {
    std::string file = mesh.substr(mesh.find_last_of('/') + 1);
    const std::string suffix = ".labels.ply";
    if (file.size() > suffix.size() && file.compare(file.size() - suffix.size(), suffix.size(), suffix) == 0)
        file = file.substr(0, file.size() - suffix.size()) + ".ply";
    const std::string dir = dir_of(mesh);
    const std::string parent = dir.substr(dir.find_last_of('/') + 1);
    return parent == "." || parent.empty() ? file : parent + "/" + file;
}

afm_region_t region(const scan2cad::Rect &r, double zmin, double zmax) {
    return afm_region_t{r.cx, r.cy, r.length, r.width, r.yaw, zmin, zmax};
}

// The sitting-working label of a chair facing the table.
afm_region_label_t chair_label(const scan2cad::Room &room, const scan2cad::Chair &ch, int number) {
    afm_region_label_t l;
    std::memset(&l, 0, sizeof l);
    std::snprintf(l.affordance, sizeof l.affordance, "sitting-working");
    std::snprintf(l.source, sizeof l.source, "chair %d (Scan2CAD model %d)", number, ch.cad);
    scan2cad::Rect hips = ch.seat;
    hips.length -= 2 * kHipsInset;
    hips.width -= 2 * kHipsInset;
    l.hips = region(hips, ch.seat_z - kHipsBelow, ch.seat_z + kHipsAbove);
    // Along the heading: from kFeetUnder behind the seat's front edge to
    // kFeetAhead in front of it.
    const double c = std::cos(ch.heading_mesh), s = std::sin(ch.heading_mesh);
    const double front = ch.seat.length / 2, u = front + (kFeetAhead - kFeetUnder) / 2;
    scan2cad::Rect feet = ch.seat;
    feet.cx += c * u;
    feet.cy += s * u;
    feet.length = kFeetAhead + kFeetUnder;
    feet.width = ch.seat.width + kFeetWider;
    l.feet = region(feet, room.floor_z - kFeetBelow, room.floor_z + kFeetAbove);
    l.has_work_surface = 1;
    l.work_surface = region(room.table.top, room.table.top_z - kWorkBelow, room.table.top_z + kWorkAbove);
    return l;
}

const char *axis_name(int a, int s) {
    static const char *names[2][3] = {{"+x", "+y", "+z"}, {"-x", "-y", "-z"}};
    return names[s < 0][a];
}

void print_report(const scan2cad::Room &room) {
    const scan2cad::Table &t = room.table;
    std::printf("floor: z = %.3f m (%zu samples)\n", room.floor_z, room.floor_points);
    std::printf("table (Scan2CAD model %d): top at z = %.3f m (%.3f m above the floor), %.2f x %.2f m, "
                "centre (%.3f, %.3f), yaw %.1f deg\n",
                t.cad, t.top_z, t.top_z - room.floor_z, t.top.length, t.top.width, t.top.cx, t.top.cy, deg(t.top.yaw));
    std::printf("chair front = CAD axis %s (the axis closest to the headings measured on the mesh)\n",
                axis_name(room.front_axis, room.front_sign));
    std::printf("%-5s %5s %6s %16s %9s %8s %11s %11s %6s %8s %s\n", "chair", "model", "points", "seat centre",
                "seat h", "seat", "heading", "heading", "diff", "table", "faces");
    std::printf("%-5s %5s %6s %16s %9s %8s %11s %11s %6s %8s %s\n", "", "", "", "x, y (m)", "(m)", "LxW (m)",
                "mesh (deg)", "CAD (deg)", "(deg)", "dist (m)", "table");
    for (size_t i = 0; i < room.chairs.size(); ++i) {
        const scan2cad::Chair &c = room.chairs[i];
        if (!c.has_seat || !c.has_back) {
            std::printf("%-5zu %5d %6zu  no %s found\n", i, c.cad, c.points, c.has_seat ? "backrest" : "seat");
            continue;
        }
        double diff = deg(c.heading_cad - c.heading_mesh);
        diff = std::remainder(diff, 360.0);
        char dist[16] = "-";
        if (c.table_distance >= 0)
            std::snprintf(dist, sizeof dist, "%.2f", c.table_distance);
        std::printf("%-5zu %5d %6zu %7.3f, %7.3f %9.3f %3.2fx%.2f %11.1f %11.1f %6.1f %8s %s\n", i, c.cad, c.points,
                    c.seat.cx, c.seat.cy, c.seat_z - room.floor_z, c.seat.length, c.seat.width, deg(c.heading_mesh),
                    deg(c.heading_cad), diff, dist, c.faces_table ? "yes" : "no");
    }
    if (room.stray_chair_points)
        std::printf("%zu chair samples lie near no annotated chair and were left out\n", room.stray_chair_points);
}

void print_objects(const scan2cad::ObjectRoom &room, const std::vector<scan2cad::Decision> &decisions) {
    if (room.levelled) {
        const afm_level_t &l = room.level;
        std::printf("levelled: the floor was %.2f degrees off level; levelled = T * scan, T =\n", l.tilt);
        for (int i = 0; i < 3; ++i)
            std::printf("  %10.7f %10.7f %10.7f %10.5f\n", l.transform[4 * i], l.transform[4 * i + 1],
                        l.transform[4 * i + 2], l.transform[4 * i + 3]);
    }
    std::printf("floor: z = %.3f m (%zu points)\n", room.floor_z, room.floor_points);
    std::printf("%-12s %6s %8s %8s %16s %11s %11s\n", "seat", "points", "floor", "seat h", "seat centre", "seat LxW",
                "heading");
    for (const scan2cad::Seat &s : room.seats) {
        const std::string name = scan2cad::object_name(s.cls, s.instance);
        if (!s.has_seat) {
            std::printf("%-12s %6zu %8.3f  no seat layer\n", name.c_str(), s.points, s.floor_z);
            continue;
        }
        char heading[16] = "none";
        if (s.has_back || s.cls == scan2cad::kSofa)
            std::snprintf(heading, sizeof heading, "%.0f deg", deg(s.heading));
        std::printf("%-12s %6zu %8.3f %8.3f %7.3f, %7.3f %5.2fx%-5.2f %11s\n", name.c_str(), s.points, s.floor_z,
                    s.seat_z - s.floor_z, s.seat.cx, s.seat.cy, s.seat.length, s.seat.width, heading);
    }
    std::printf("%-12s %6s %8s %8s %16s %11s %11s\n", "surface", "points", "floor", "top h", "top centre", "top LxW",
                "yaw");
    for (const scan2cad::Surface &s : room.surfaces) {
        const std::string name = scan2cad::object_name(s.cls, s.instance);
        if (!s.has_top) {
            std::printf("%-12s %6zu %8.3f  no top layer\n", name.c_str(), s.points, s.floor_z);
            continue;
        }
        std::printf("%-12s %6zu %8.3f %8.3f %7.3f, %7.3f %5.2fx%-5.2f %7.0f deg\n", name.c_str(), s.points, s.floor_z,
                    s.top_z - s.floor_z, s.top.cx, s.top.cy, s.top.length, s.top.width, deg(s.top.yaw));
    }
    std::printf("decisions:\n");
    for (const scan2cad::Decision &d : decisions)
        std::printf("  %-12s %-18s %s\n", d.object.c_str(),
                    d.dont_care ? "don't care" : d.affordance.empty() ? "-" : d.affordance.c_str(), d.why.c_str());
}

// Labels from a labelled mesh and its Scan2CAD annotation.
void label_scan2cad(const std::string &mesh, const std::string &annotation, bool report, afm_labels_t *labels) {
    const std::vector<scan2cad::CadObject> cad = scan2cad::read_annotation(annotation);
    const scan2cad::Room room = scan2cad::measure(mesh, cad, scan2cad::Params());
    if (report)
        print_report(room);
    for (size_t i = 0; i < room.chairs.size(); ++i)
        if (room.chairs[i].faces_table) {
            const afm_region_label_t l = chair_label(room, room.chairs[i], static_cast<int>(i));
            if (afm_labels_add_region(labels, &l) != AFM_OK)
                throw std::runtime_error(std::string("chair ") + std::to_string(i) + ": " + afm_error_detail());
        }
}

// Labels from a cloud's object instances (--cloud).
void label_objects(const std::string &cloud, bool level, bool report, afm_labels_t *labels) {
    scan2cad::ObjectParams op;
    op.level = level;
    const scan2cad::ObjectRoom room = scan2cad::measure_objects(cloud, op);
    std::vector<scan2cad::Decision> decisions;
    const std::vector<afm_region_label_t> regions = scan2cad::object_labels(room, scan2cad::RuleParams(), decisions);
    if (report)
        print_objects(room, decisions);
    for (const afm_region_label_t &l : regions)
        if (afm_labels_add_region(labels, &l) != AFM_OK)
            throw std::runtime_error(std::string(l.source) + ": " + afm_error_detail());
}

} // namespace

int main(int argc, char **argv) {
    afm_tools::program = "afm-scan2cad";
    std::string mesh = "../shared/data/scannet-scene0470_00/scene0470_00_vh_clean_2.labels.ply";
    std::string annotation, out, scene, cloud;
    bool report = false, mesh_given = false, level = false;
    static const option opts[] = {{"cloud", required_argument, nullptr, 'c'},
                                  {"mesh", required_argument, nullptr, 'm'},
                                  {"annotation", required_argument, nullptr, 'a'},
                                  {"out", required_argument, nullptr, 'o'},
                                  {"scene", required_argument, nullptr, 's'},
                                  {"report", no_argument, nullptr, 'r'},
                                  {"level", no_argument, nullptr, 'l'},
                                  {"help", no_argument, nullptr, 'h'},
                                  {nullptr, 0, nullptr, 0}};
    int c;
    while ((c = getopt_long(argc, argv, "c:m:a:o:rlh", opts, nullptr)) != -1) {
        switch (c) {
        case 'c': cloud = optarg; break;
        case 'm': mesh = optarg, mesh_given = true; break;
        case 'a': annotation = optarg; break;
        case 'o': out = optarg; break;
        case 's': scene = optarg; break;
        case 'r': report = true; break;
        case 'l': level = true; break;
        case 'h': std::fputs(kUsage, stdout); return 0;
        default: std::fputs("Try 'afm-scan2cad --help'.\n", stderr); return 2;
        }
    }
    if (optind != argc)
        usage_error(std::string("unexpected argument '") + argv[optind] + "'");
    if (out.empty() && !report)
        usage_error("nothing to do: give --out FILE, --report or both");
    if (level && cloud.empty())
        usage_error("--level goes with --cloud");
    if (!cloud.empty() && (mesh_given || !annotation.empty()))
        usage_error("--cloud takes the place of --mesh and --annotation");
    if (annotation.empty())
        annotation = dir_of(mesh) + "/example_annotation.json";
    if (scene.empty())
        scene = default_scene(cloud.empty() ? mesh : cloud);

    afm_labels_t *labels = nullptr;
    try {
        labels = afm_labels_create();
        if (!labels)
            throw std::runtime_error("out of memory");
        if (!cloud.empty())
            label_objects(cloud, level, report, labels);
        else
            label_scan2cad(mesh, annotation, report, labels);
        if (!out.empty() && afm_labels_save(labels, scene.c_str(), out.c_str()) != AFM_OK)
            throw std::runtime_error(afm_error_detail());
        if (!out.empty())
            std::fprintf(stderr, "afm-scan2cad: %zu region labels written to %s\n", afm_labels_region_count(labels),
                         out.c_str());
    } catch (const std::exception &e) {
        std::fprintf(stderr, "afm-scan2cad: %s\n", e.what());
        afm_labels_destroy(labels);
        return 1;
    }
    afm_labels_destroy(labels);
    return 0;
}
