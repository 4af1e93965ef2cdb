// The 3D skeleton map as a PLY of line segments (afm_map_save_ply): a
// vertex per joint and an edge per limb, the format's own way to hold
// lines, which MeshLab and CloudCompare draw; the scan's points ride along
// as grey vertices so the skeletons are seen in the room.
#include "map/map_impl.h"

#include "common/internal.h"
#include "common/file_io.h"
#include "image/image.h"

#include <cstring>

using afm::fail;

namespace {

void put(std::string &out, const void *p, size_t n) { out.append(static_cast<const char *>(p), n); }

// x, y, z as float32 then r, g, b as uint8, little-endian (x86 and ARM).
void vertex(std::string &out, const float p[3], const unsigned char rgb[3]) {
    put(out, p, 12);
    put(out, rgb, 3);
}

} // namespace

extern "C" int afm_map_save_ply(const afm_map_t *map, const afm_cloud_t *cloud, const char *path) {
    return afm::guard([&] {
        if (!map || !path)
            fail(AFM_EINVAL, "afm_map_save_ply: NULL argument");
        static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "binary_little_endian PLY written natively");
        const size_t scan = cloud ? afm_cloud_size(cloud) : 0;
        size_t skeletons = 0;
        for (const auto &L : map->layers)
            skeletons += L.skeletons.size();
        const size_t verts = scan + skeletons * AFM_JOINT_COUNT, edges = skeletons * AFM_BONE_COUNT;
        std::string out = "ply\nformat binary_little_endian 1.0\ncomment afm skeleton map: " +
                          std::to_string(skeletons) + " skeletons, " + std::to_string(scan) +
                          " scan points\nelement vertex " + std::to_string(verts) +
                          "\nproperty float x\nproperty float y\nproperty float z\n"
                          "property uchar red\nproperty uchar green\nproperty uchar blue\n"
                          "element edge " + std::to_string(edges) +
                          "\nproperty int vertex1\nproperty int vertex2\n"
                          "property uchar red\nproperty uchar green\nproperty uchar blue\nend_header\n";
        if (verts > 0x7fffffff)
            fail(AFM_EINVAL, "afm_map_save_ply: %zu vertices do not fit PLY int indices", verts);
        out.reserve(out.size() + verts * 15 + edges * 11);
        const unsigned char grey[3] = {150, 150, 150};
        const float *xyz = scan ? afm_cloud_points(cloud) : nullptr;
        for (size_t i = 0; i < scan; ++i)
            vertex(out, xyz + 3 * i, grey);
        std::vector<std::array<unsigned char, 3>> colour;
        for (size_t a = 0; a < map->layers.size(); ++a) {
            const auto &L = map->layers[a];
            const cv::Scalar c = afm::image::affordance_colour(L.model.skeleton.name, a); // BGR
            const unsigned char rgb[3] = {static_cast<unsigned char>(c[2]), static_cast<unsigned char>(c[1]),
                                          static_cast<unsigned char>(c[0])};
            for (const afm_map_skeleton_t &s : L.skeletons) {
                const afm_pose_t pose{s.x, s.y, s.z, s.theta};
                float j[AFM_JOINT_COUNT][3];
                afm_skeleton_place(&L.model.skeleton, &pose, j);
                for (int k = 0; k < AFM_JOINT_COUNT; ++k)
                    vertex(out, j[k], rgb);
                colour.push_back({rgb[0], rgb[1], rgb[2]});
            }
        }
        for (size_t s = 0; s < skeletons; ++s)
            for (int b = 0; b < AFM_BONE_COUNT; ++b) {
                int ja, jb;
                afm_skeleton_bone(b, &ja, &jb);
                const int32_t v[2] = {static_cast<int32_t>(scan + s * AFM_JOINT_COUNT + ja),
                                      static_cast<int32_t>(scan + s * AFM_JOINT_COUNT + jb)};
                put(out, v, 8);
                put(out, colour[s].data(), 3);
            }
        afm::io::write_file_atomic(path, out);
    });
}
