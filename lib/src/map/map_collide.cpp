// The optional 3D check of the skeleton map (afm_map_params_t.check_collisions):
// each skeleton's limbs as capsules against the scanned surface, with FCL
// against an OctoMap of it. A library rather than hand-written
// segment-box tests: FCL's octree traversal prunes free space, and capsules
// against boxes is exactly what it is for.
#include "map/map_impl.h"

#include "common/internal.h"
#include "scene/scene_impl.h"

#include <fcl/geometry/octree/octree.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/narrowphase/collision.h>
#include <octomap/OcTree.h>

#include <Eigen/Geometry>

#include <memory>

namespace afm {
namespace map {

namespace {

// The scene's surface as an FCL octree at half the voxel size: the mean
// point of every occupied fine cell (afm_scene::surface). Whole voxels would
// make every surface up to a voxel thicker than it is, and a person who
// sits or leans touches surfaces.
std::shared_ptr<fcl::OcTree<double>> octree_of(const afm_scene &s) {
    auto tree = std::make_shared<octomap::OcTree>(s.info.resolution / 2);
    for (size_t i = 0; i + 2 < s.surface.size(); i += 3)
        tree->updateNode(octomap::point3d(s.surface[i], s.surface[i + 1], s.surface[i + 2]), true, true);
    tree->updateInnerOccupancy();
    return std::make_shared<fcl::OcTree<double>>(std::shared_ptr<const octomap::OcTree>(tree));
}

// Joints that rest on the scene in the thesis's activities — hands on the
// desk, hips on the seat, feet on the floor (and the knees between them) —
// touch occupied voxels by design, more so as a voxel's box reaches up to
// 10 cm past the surface it holds. Limbs ending at them are not checked;
// the head, neck, torso and upper arms must be free.
bool bears_on_surfaces(int joint) {
    switch (joint) {
    case AFM_JOINT_LEFT_HAND: case AFM_JOINT_RIGHT_HAND: case AFM_JOINT_LEFT_HIP: case AFM_JOINT_RIGHT_HIP:
    case AFM_JOINT_LEFT_KNEE: case AFM_JOINT_RIGHT_KNEE: case AFM_JOINT_LEFT_FOOT: case AFM_JOINT_RIGHT_FOOT:
        return true;
    default:
        return false;
    }
}

bool limbs_collide(const afm_skeleton_t &sk, const afm_map_skeleton_t &s, double radius,
                   fcl::CollisionObject<double> &scene) {
    afm_pose_t pose{s.x, s.y, s.z, s.theta};
    float j[AFM_JOINT_COUNT][3];
    afm_skeleton_place(&sk, &pose, j);
    for (int b = 0; b < AFM_BONE_COUNT; ++b) {
        int ja, jb;
        afm_skeleton_bone(b, &ja, &jb);
        if (bears_on_surfaces(ja) || bears_on_surfaces(jb))
            continue;
        const Eigen::Vector3d p(j[ja][0], j[ja][1], j[ja][2]), q(j[jb][0], j[jb][1], j[jb][2]);
        const double len = (q - p).norm();
        // FCL's capsule lies along its z axis, centred on its origin.
        Eigen::Transform<double, 3, Eigen::Isometry> tf = Eigen::Transform<double, 3, Eigen::Isometry>::Identity();
        tf.translation() = 0.5 * (p + q);
        if (len > 1e-9)
            tf.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), (q - p) / len).toRotationMatrix();
        fcl::CollisionObject<double> limb(std::make_shared<fcl::Capsule<double>>(radius, len), tf);
        fcl::CollisionRequest<double> req;
        fcl::CollisionResult<double> res;
        if (fcl::collide(&limb, &scene, req, res) > 0)
            return true;
    }
    return false;
}

} // namespace

void check_collisions(Layer &L, const afm_map_params_t &p, const afm_scene_t *scene) {
    if (!p.check_collisions || L.skeletons.empty())
        return;
    fcl::CollisionObject<double> world(octree_of(*scene), Eigen::Transform<double, 3, Eigen::Isometry>::Identity());
    std::vector<afm_map_skeleton_t> kept;
    for (afm_map_skeleton_t &s : L.skeletons) {
        s.collides = limbs_collide(L.model.skeleton, s, p.limb_radius, world) ? 1 : 0;
        if (!(s.collides && p.drop_collisions))
            kept.push_back(s);
    }
    L.skeletons.swap(kept);
}

} // namespace map
} // namespace afm
