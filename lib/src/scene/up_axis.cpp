// Which way is up (afm/level.h): the six axis rotations, and the search
// for the axis a cloud's floor faces when it is not +z (a depth camera's
// frame, a mesh exported y-up).
#include "afm/level.h"
#include "scene/level_impl.h"

#include "common/internal.h"

#include <cmath>
#include <cstring>

using afm::fail;

namespace {

// Rows of the rotation turning each axis onto +z; each is right-handed
// (determinant 1), so a cloud is turned, never mirrored.
constexpr double kRot[6][9] = {
    {0, 1, 0, 0, 0, 1, 1, 0, 0},   // +x up: y, z, x
    {0, 1, 0, 0, 0, -1, -1, 0, 0}, // -x up: y, -z, -x
    {1, 0, 0, 0, 0, -1, 0, 1, 0},  // +y up: x, -z, y
    {1, 0, 0, 0, 0, 1, 0, -1, 0},  // -y up: x, z, -y (a camera's forward becomes y)
    {1, 0, 0, 0, 1, 0, 0, 0, 1},   // +z up: as it is
    {1, 0, 0, 0, -1, 0, 0, 0, -1}, // -z up: x, -y, -z
};
const char *const kNames[6] = {"x", "-x", "y", "-y", "z", "-z"};

void fill(int up, double *T) {
    std::memset(T, 0, 16 * sizeof(double));
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            T[4 * i + j] = kRot[up][3 * i + j];
    T[15] = 1;
}

afm_cloud turned(const afm_cloud &c, int up) {
    afm_cloud out;
    out.xyz.resize(c.xyz.size());
    const double *R = kRot[up];
    for (size_t i = 0; i + 2 < c.xyz.size(); i += 3)
        for (int a = 0; a < 3; ++a)
            out.xyz[i + a] = static_cast<float>(R[3 * a] * c.xyz[i] + R[3 * a + 1] * c.xyz[i + 1] + R[3 * a + 2] * c.xyz[i + 2]);
    return out;
}

} // namespace

extern "C" {

int afm_up_from_name(const char *name, afm_up_t *out) {
    return afm::guard([&] {
        if (!name || !out)
            fail(AFM_EINVAL, "afm_up_from_name: NULL argument");
        const char *n = name[0] == '+' ? name + 1 : name;
        for (int k = 0; k < 6; ++k)
            if (std::strcmp(n, kNames[k]) == 0) {
                *out = static_cast<afm_up_t>(k);
                return;
            }
        fail(AFM_EINVAL, "up axis '%s': expected x, y, z, -x, -y or -z", name);
    });
}

const char *afm_up_name(int up) { return up >= 0 && up < 6 ? kNames[up] : "?"; }

int afm_up_transform(int up, double transform[16]) {
    return afm::guard([&] {
        if (!transform)
            fail(AFM_EINVAL, "afm_up_transform: NULL transform");
        if (up < 0 || up > 5)
            fail(AFM_EINVAL, "afm_up_transform: up = %d, expected an afm_up_t (0..5)", up);
        fill(up, transform);
    });
}

int afm_level_find_up(const afm_cloud_t *cloud, const afm_level_params_t *params, afm_up_t *up, afm_level_t *level) {
    return afm::guard([&] {
        if (!cloud || !up)
            fail(AFM_EINVAL, "afm_level_find_up: NULL argument");
        const afm_level_params_t p = afm::level::checked(params);
        int best = -1;
        afm_level_t best_level{};
        // The frames clouds come in, most common first: a map (+z), a depth
        // camera (-y), a mesh exported y-up (+y). A box-shaped room has a
        // floor-like face on every side (its walls, seen from inside, have
        // nothing beyond them), so the first axis that has one wins, not
        // the one whose face holds the most points.
        const int order[6] = {AFM_UP_Z, AFM_UP_NEG_Y, AFM_UP_Y, AFM_UP_X, AFM_UP_NEG_X, AFM_UP_NEG_Z};
        for (int k : order) {
            afm_level_t l{};
            try {
                if (k == AFM_UP_Z)
                    afm::level::estimate(*cloud, p, l);
                else
                    afm::level::estimate(turned(*cloud, k), p, l);
            } catch (const afm::Error &e) {
                if (e.code() != AFM_ENOTFOUND)
                    throw;
                continue;
            }
            best = k;
            best_level = l;
            break;
        }
        if (best < 0)
            fail(AFM_ENOTFOUND, "levelling: no floor faces any of the six axes (not a room's scan, or too little "
                                "of its floor seen)");
        *up = static_cast<afm_up_t>(best);
        if (level)
            *level = best_level;
    });
}

} // extern "C"
