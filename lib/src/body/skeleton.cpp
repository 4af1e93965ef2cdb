// Skeleton templates as values: joint names, placing a template at a pose
// (thesis §3.2.7.1, eq. 3.21), turning a recorded skeleton into a template,
// and k-means over templates (how the thesis derived its three templates).
#include "afm/body.h"
#include "common/internal.h"
#include "common/splitmix64.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <utility>
#include <vector>

namespace {

const char *const kJointNames[AFM_JOINT_COUNT] = {
    "head",     "neck",      "torso",     "left_shoulder", "left_elbow", "right_shoulder", "right_elbow", "left_hip",
    "left_knee", "right_hip", "right_knee", "left_hand",     "right_hand", "left_foot",      "right_foot",
};

// Below this length (metres) the hip and shoulder left-right vectors give no
// usable heading: the person is seen end-on or the tracker collapsed them.
const double kMinLateral = 1e-3;

bool finite3(const float p[3]) { return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]); }

void check_template(const afm_skeleton_t &t, size_t index) {
    if (!std::isfinite(t.torso_height))
        afm::fail(AFM_EINVAL, "sample %zu: torso_height is not finite", index);
    for (int j = 0; j < AFM_JOINT_COUNT; ++j)
        if (!finite3(t.joints[j]))
            afm::fail(AFM_EINVAL, "sample %zu: joint '%s' is not finite", index, kJointNames[j]);
}

// k-means draws from afm::SplitMix64 (common/splitmix64.h), the same on every
// platform, so that it gives the same clusters everywhere for a given seed.
using afm::SplitMix64;

// A template as a point in R^46: 45 joint coordinates and the torso height.
// The distance of afm_skeleton_kmeans is the squared Euclidean distance here.
const int kDim = AFM_JOINT_COUNT * 3 + 1;

void to_vec(const afm_skeleton_t &t, double *v) {
    for (int j = 0; j < AFM_JOINT_COUNT; ++j)
        for (int c = 0; c < 3; ++c)
            v[j * 3 + c] = t.joints[j][c];
    v[kDim - 1] = t.torso_height;
}

double dist2(const double *a, const double *b) {
    double d = 0;
    for (int i = 0; i < kDim; ++i)
        d += (a[i] - b[i]) * (a[i] - b[i]);
    return d;
}

// Index of the sample chosen with probability proportional to weight[i];
// falls back to a uniform choice when every weight is zero (all samples
// coincide with a centre already chosen).
size_t weighted_pick(const std::vector<double> &weight, SplitMix64 &rng) {
    double total = 0;
    for (double w : weight)
        total += w;
    size_t n = weight.size();
    if (!(total > 0))
        return static_cast<size_t>(rng.uniform() * static_cast<double>(n)) % n;
    double target = rng.uniform() * total, cum = 0;
    for (size_t i = 0; i < n; ++i) {
        cum += weight[i];
        if (weight[i] > 0 && cum > target)
            return i;
    }
    for (size_t i = n; i-- > 0;) // rounding left target just above the sum
        if (weight[i] > 0)
            return i;
    return 0;
}

// Lloyd iterations stop when no assignment changes; this cap only guards
// against cycling caused by floating-point ties.
const int kMaxIterations = 500;

} // namespace

extern "C" {

const char *afm_joint_name(int joint) {
    if (joint < 0 || joint >= AFM_JOINT_COUNT)
        return nullptr;
    return kJointNames[joint];
}

int afm_skeleton_bone(int i, int *a, int *b) {
    static const int kBones[AFM_BONE_COUNT][2] = {
        {AFM_JOINT_HEAD, AFM_JOINT_NECK},           {AFM_JOINT_NECK, AFM_JOINT_TORSO},
        {AFM_JOINT_NECK, AFM_JOINT_LEFT_SHOULDER},  {AFM_JOINT_LEFT_SHOULDER, AFM_JOINT_LEFT_ELBOW},
        {AFM_JOINT_LEFT_ELBOW, AFM_JOINT_LEFT_HAND}, {AFM_JOINT_NECK, AFM_JOINT_RIGHT_SHOULDER},
        {AFM_JOINT_RIGHT_SHOULDER, AFM_JOINT_RIGHT_ELBOW}, {AFM_JOINT_RIGHT_ELBOW, AFM_JOINT_RIGHT_HAND},
        {AFM_JOINT_TORSO, AFM_JOINT_LEFT_HIP},      {AFM_JOINT_LEFT_HIP, AFM_JOINT_LEFT_KNEE},
        {AFM_JOINT_LEFT_KNEE, AFM_JOINT_LEFT_FOOT}, {AFM_JOINT_TORSO, AFM_JOINT_RIGHT_HIP},
        {AFM_JOINT_RIGHT_HIP, AFM_JOINT_RIGHT_KNEE}, {AFM_JOINT_RIGHT_KNEE, AFM_JOINT_RIGHT_FOOT},
    };
    if (i < 0 || i >= AFM_BONE_COUNT || !a || !b)
        return AFM_ERANGE;
    *a = kBones[i][0];
    *b = kBones[i][1];
    return AFM_OK;
}

void afm_skeleton_place(const afm_skeleton_t *t, const afm_pose_t *pose, float out[AFM_JOINT_COUNT][3]) {
    afm::guard([&] {
        if (!t || !pose || !out)
            afm::fail(AFM_EINVAL, "afm_skeleton_place: NULL argument");
        // Eq. 3.21: H_w(g) = [x y z]^T + R_z(theta) H_l; only yaw, since a
        // person's torso stays upright relative to the floor.
        const double c = std::cos(pose->theta), s = std::sin(pose->theta);
        for (int j = 0; j < AFM_JOINT_COUNT; ++j) {
            const double x = t->joints[j][0], y = t->joints[j][1], z = t->joints[j][2];
            out[j][0] = static_cast<float>(pose->x + c * x - s * y);
            out[j][1] = static_cast<float>(pose->y + s * x + c * y);
            out[j][2] = static_cast<float>(pose->z + z);
        }
    });
}

int afm_skeleton_normalize(const float raw[AFM_JOINT_COUNT][3], float floor_z, const char *name,
                           afm_skeleton_t *out) {
    return afm::guard([&] {
        if (!raw || !out)
            afm::fail(AFM_EINVAL, "afm_skeleton_normalize: NULL argument");
        if (!std::isfinite(floor_z))
            afm::fail(AFM_EINVAL, "afm_skeleton_normalize: floor_z is not finite");
        for (int j = 0; j < AFM_JOINT_COUNT; ++j)
            if (!finite3(raw[j]))
                afm::fail(AFM_EINVAL, "afm_skeleton_normalize: joint '%s' is not finite", kJointNames[j]);
        if (name && std::strlen(name) >= AFM_SKELETON_NAME_MAX)
            afm::fail(AFM_EINVAL, "afm_skeleton_normalize: name is longer than %d characters",
                      AFM_SKELETON_NAME_MAX - 1);

        // The person's left, from the right-to-left vectors of hips and
        // shoulders summed (either alone is noisy when an arm or leg is
        // occluded), projected on the floor: only yaw is removed (§3.2.7.1
        // places templates by yaw alone), so a lean stays in the template.
        double lx = 0, ly = 0;
        for (auto pr : {std::make_pair(AFM_JOINT_LEFT_HIP, AFM_JOINT_RIGHT_HIP),
                        std::make_pair(AFM_JOINT_LEFT_SHOULDER, AFM_JOINT_RIGHT_SHOULDER)}) {
            lx += static_cast<double>(raw[pr.first][0]) - raw[pr.second][0];
            ly += static_cast<double>(raw[pr.first][1]) - raw[pr.second][1];
        }
        const double len = std::hypot(lx, ly);
        if (!(len >= kMinLateral))
            afm::fail(AFM_EINVAL, "afm_skeleton_normalize: hips and shoulders are %.2g m apart across the body, "
                                  "too close to give a heading",
                      len);
        lx /= len;
        ly /= len;
        // Facing = left x up (right-handed, z up): left +y gives facing +x.
        const double fx = ly, fy = -lx;

        afm_skeleton_t t;
        std::memset(&t, 0, sizeof t);
        if (name)
            std::memcpy(t.name, name, std::strlen(name));
        const double ox = raw[AFM_JOINT_TORSO][0], oy = raw[AFM_JOINT_TORSO][1], oz = raw[AFM_JOINT_TORSO][2];
        for (int j = 0; j < AFM_JOINT_COUNT; ++j) {
            const double dx = raw[j][0] - ox, dy = raw[j][1] - oy, dz = raw[j][2] - oz;
            t.joints[j][0] = static_cast<float>(dx * fx + dy * fy);
            t.joints[j][1] = static_cast<float>(dx * lx + dy * ly);
            t.joints[j][2] = static_cast<float>(dz);
        }
        // Exactly zero, whatever rounding did above.
        t.joints[AFM_JOINT_TORSO][0] = t.joints[AFM_JOINT_TORSO][1] = t.joints[AFM_JOINT_TORSO][2] = 0.0f;
        t.torso_height = static_cast<float>(oz - static_cast<double>(floor_z));
        *out = t;
    });
}

int afm_skeleton_kmeans(const afm_skeleton_t *samples, size_t n, int k, uint64_t seed, afm_skeleton_t *centroids,
                        int *assignment) {
    return afm::guard([&] {
        if (!samples || !centroids)
            afm::fail(AFM_EINVAL, "afm_skeleton_kmeans: NULL argument");
        if (k < 1 || static_cast<size_t>(k) > n)
            afm::fail(AFM_EINVAL, "afm_skeleton_kmeans: k = %d, but it must be in [1, n] with n = %zu", k, n);
        for (size_t i = 0; i < n; ++i)
            check_template(samples[i], i);

        const size_t K = static_cast<size_t>(k);
        std::vector<double> x(n * kDim), c(K * kDim);
        for (size_t i = 0; i < n; ++i)
            to_vec(samples[i], &x[i * kDim]);

        // k-means++ seeding (Arthur & Vassilvitskii 2007): each next centre is
        // a sample drawn with probability proportional to its squared
        // distance to the nearest centre chosen so far.
        SplitMix64 rng{seed};
        std::vector<double> d2(n, std::numeric_limits<double>::infinity());
        for (size_t m = 0; m < K; ++m) {
            size_t pick = m == 0 ? static_cast<size_t>(rng.uniform() * static_cast<double>(n)) % n : weighted_pick(d2, rng);
            std::copy(&x[pick * kDim], &x[pick * kDim] + kDim, &c[m * kDim]);
            for (size_t i = 0; i < n; ++i)
                d2[i] = std::min(d2[i], dist2(&x[i * kDim], &c[m * kDim]));
        }

        // Lloyd iterations. Ties go to the lowest cluster index; sums run in
        // sample order, so the result depends on the input and seed only.
        std::vector<int> a(n, -1);
        std::vector<double> best(n);
        std::vector<size_t> size(K);
        for (int it = 0; it < kMaxIterations; ++it) {
            bool changed = false;
            for (size_t i = 0; i < n; ++i) {
                int arg = 0;
                double bd = dist2(&x[i * kDim], &c[0]);
                for (size_t m = 1; m < K; ++m) {
                    double d = dist2(&x[i * kDim], &c[m * kDim]);
                    if (d < bd) {
                        bd = d;
                        arg = static_cast<int>(m);
                    }
                }
                best[i] = bd;
                if (a[i] != arg) {
                    a[i] = arg;
                    changed = true;
                }
            }
            // An empty cluster takes the sample farthest from its centre
            // (lowest index on ties): deterministic, and it lowers the cost.
            std::fill(size.begin(), size.end(), 0);
            for (size_t i = 0; i < n; ++i)
                ++size[static_cast<size_t>(a[i])];
            for (size_t m = 0; m < K; ++m) {
                if (size[m] != 0)
                    continue;
                size_t far = n;
                for (size_t i = 0; i < n; ++i)
                    if (size[static_cast<size_t>(a[i])] > 1 && (far == n || best[i] > best[far]))
                        far = i;
                if (far == n)
                    afm::fail(AFM_EINTERNAL, "afm_skeleton_kmeans: no sample to re-seed an empty cluster");
                --size[static_cast<size_t>(a[far])];
                a[far] = static_cast<int>(m);
                best[far] = 0;
                size[m] = 1;
                changed = true;
            }
            std::fill(c.begin(), c.end(), 0.0);
            for (size_t i = 0; i < n; ++i)
                for (int d = 0; d < kDim; ++d)
                    c[static_cast<size_t>(a[i]) * kDim + d] += x[i * kDim + d];
            for (size_t m = 0; m < K; ++m)
                for (int d = 0; d < kDim; ++d)
                    c[m * kDim + d] /= static_cast<double>(size[m]);
            if (!changed)
                break;
        }

        for (size_t m = 0; m < K; ++m) {
            afm_skeleton_t t;
            std::memset(&t, 0, sizeof t);
            std::snprintf(t.name, sizeof t.name, "cluster-%zu", m);
            for (int j = 0; j < AFM_JOINT_COUNT; ++j)
                for (int d = 0; d < 3; ++d)
                    t.joints[j][d] = static_cast<float>(c[m * kDim + static_cast<size_t>(j) * 3 + d]);
            t.torso_height = static_cast<float>(c[m * kDim + kDim - 1]);
            centroids[m] = t;
        }
        if (assignment)
            std::copy(a.begin(), a.end(), assignment);
    });
}

} // extern "C"
