// afm-scan2cad's parts: the Scan2CAD annotation in scan coordinates, and the
// furniture measured on ScanNet's labelled mesh. Errors are thrown as
// std::runtime_error with a message that names the file; main() prints them.
#ifndef AFM_TOOLS_SCAN2CAD_H
#define AFM_TOOLS_SCAN2CAD_H

#include "afm/afm.h"
#include "surfaces.h"

#include <Eigen/Geometry>

#include <string>
#include <vector>

namespace scan2cad {

struct CloudDeleter {
    void operator()(afm_cloud_t *c) const { afm_cloud_destroy(c); }
};

// ShapeNet synset ids Scan2CAD uses for the categories afm labels.
constexpr const char *kChairCat = "03001627";
constexpr const char *kTableCat = "04379243";

// One aligned CAD model, in scan coordinates.
struct CadObject {
    int index = 0;            // position in aligned_models
    std::string catid, id_cad;
    Eigen::Affine3d pose;     // CAD frame -> scan frame: inv(T_scan) * T_cad
    Eigen::Vector3d centre;   // the model's bbox centre in the scan
    // The yaw (radians, about +z) of CAD axis a (0 = x, 1 = y, 2 = z) with
    // sign s (+1 or -1), projected onto the floor.
    double axis_yaw(int a, int s) const;
};

// Reads a Scan2CAD annotation file: a JSON list of alignments (the first is
// used; example_annotation.json holds one) or one alignment object, with
// top-level "trs" (scan to world) and "aligned_models" (each with "trs":
// translation, rotation as a w-first quaternion, scale; "center"; "catid_cad").
std::vector<CadObject> read_annotation(const std::string &path);

// NYU40 class ids of ScanNet's labels.
constexpr uint32_t kWall = 1, kFloor = 2, kChair = 5, kTable = 7;


struct Table {
    int cad = -1;        // annotation index, -1 when none was annotated
    double top_z = 0;    // height of the top surface, metres (map frame)
    Rect top;            // the top's extent, oriented along its long side
    size_t points = 0;   // samples on the top
};

struct Chair {
    int cad = 0;              // annotation index
    size_t points = 0;        // chair samples assigned to it
    bool has_seat = false, has_back = false;
    double seat_z = 0;        // seat top, metres (map frame)
    Rect seat;                // in the chair's frame: yaw = heading_mesh
    double heading_mesh = 0;  // radians: from the backrest's centroid to the seat's
    double heading_cad = 0;   // radians: the CAD front axis chosen for all chairs
    double table_distance = -1; // metres from the seat centre to the nearest table top ahead (±45°), -1: none
    bool faces_table = false;
};

struct Room {
    double floor_z = 0;
    size_t floor_points = 0;
    Table table;
    std::vector<Chair> chairs;
    int front_axis = 2, front_sign = 1; // the CAD axis that is a chair's front
    size_t stray_chair_points = 0;      // chair samples near no annotated chair
};

// Tunables of the measurement; defaults as documented in docs/scannet.md.
struct Params {
    double spacing = 0.01;       // mesh sampling, metres
    double assign_radius = 0.75; // chair samples farther from every annotated chair are strays, metres
    double seat_lo = 0.30, seat_hi = 0.60; // seat search band above the floor, metres
    double table_lo = 0.55, table_hi = 0.95;
    double back_above_seat = 0.20; // backrest = chair samples this far above the seat top, metres
    // A chair faces the table when some of the table top lies within
    // facing_half_angle of its heading and within reach of the seat centre:
    // the template's hands are 0.35-0.39 m ahead of its hips, and the hips
    // may sit up to ~0.17 m ahead of the seat centre.
    double reach = 0.60;                         // metres
    double facing_half_angle = 0.7853981633974483; // 45 degrees
};

// Loads the labelled mesh and measures floor, table and chairs against the
// annotation. Throws naming mesh_path when the mesh has no labels or lacks
// a floor, a table or a chair.
Room measure(const std::string &mesh_path, const std::vector<CadObject> &cad, const Params &p);

} // namespace scan2cad

#endif
