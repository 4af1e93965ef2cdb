// Raised seats (issue #22): the thesis searches torso heights within one
// voxel of the template's (§3.2.6), so a person on a bar stool or a high
// chair is never posed. The scene lists the small up-facing surfaces with
// room above them at seat heights the template's band does not reach; the
// pose grid adds one torso level for each (features/pose_iter.cpp).
#include "scene/scene_impl.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <tuple>
#include <vector>

namespace afm {
namespace scene {
namespace {

constexpr double kLowest = 0.30, kHighest = 0.85; // seat tops over the floor, metres
constexpr float kMinUp = 0.5f;                   // normal z of an up-facing voxel (voxel normals are means: shorter at edges)
constexpr double kHeadroom = 0.30;               // free space above a seat, metres
// A seat's size: a stool's 0.3 m disc to a bench 0.45 m deep and 1.3 m
// long. Desks and tables are deeper (0.6 m and more) or larger; a small
// side table is not, and the classifier has to tell it from a stool.
constexpr double kMinArea = 0.05, kMaxArea = 0.6; // m²
constexpr double kMinWidth = 0.2, kMaxWidth = 0.7, kMaxLength = 2.0; // metres, across and along the patch
// Patches this close (metres, across x and y) join: a real scan's table top
// broken by clutter and holes into pieces under 1 m² is one table, not a
// row of seats. Bar stools 0.55 m apart may join into a bench of them.
constexpr double kBridge = 0.2;

struct Voxel {
    int x, y, z;
};

// Union-find over the candidate voxels (path halving).
int root(std::vector<int> &parent, int i) {
    while (parent[i] != i)
        i = parent[i] = parent[parent[i]];
    return i;
}

// The extents of a set of (y, x) voxel columns along its principal axes
// (its 2x2 covariance's eigenvectors), voxel edges included: a bench turned
// 45 degrees is as narrow as one square to the grid.
void extents(const std::pair<int, int> *cols, size_t n, double r, double &width, double &length) {
    double mx = 0, my = 0;
    for (size_t i = 0; i < n; ++i) {
        mx += cols[i].second;
        my += cols[i].first;
    }
    mx /= static_cast<double>(n);
    my /= static_cast<double>(n);
    double sxx = 0, sxy = 0, syy = 0;
    for (size_t i = 0; i < n; ++i) {
        const double dx = cols[i].second - mx, dy = cols[i].first - my;
        sxx += dx * dx;
        sxy += dx * dy;
        syy += dy * dy;
    }
    const double angle = 0.5 * std::atan2(2 * sxy, sxx - syy); // the major axis
    const double ux = std::cos(angle), uy = std::sin(angle);
    double a0 = INFINITY, a1 = -INFINITY, b0 = INFINITY, b1 = -INFINITY;
    for (size_t i = 0; i < n; ++i) {
        const double dx = cols[i].second - mx, dy = cols[i].first - my;
        const double a = dx * ux + dy * uy, b = -dx * uy + dy * ux;
        a0 = std::min(a0, a);
        a1 = std::max(a1, a);
        b0 = std::min(b0, b);
        b1 = std::max(b1, b);
    }
    length = (a1 - a0 + 1) * r;
    width = (b1 - b0 + 1) * r;
    if (width > length)
        std::swap(width, length);
}

} // namespace

std::vector<afm_seat_t> find_seats(const afm_scene &s) {
    const afm_scene_info_t &g = s.info;
    const double r = g.resolution;
    // The layers holding heights kLowest .. kHighest; a patch's own height
    // (from its points, below) decides.
    const int z0 = std::max(0, s.cell_of(g.floor_z + kLowest, 2));
    const int z1 = std::min(g.nz - 1, s.cell_of(g.floor_z + kHighest, 2));
    const int room = static_cast<int>(std::ceil(kHeadroom / r - 1e-9));
    std::vector<Voxel> cand;
    std::vector<int> at(static_cast<size_t>(g.nx) * g.ny * std::max(0, z1 - z0 + 1), -1);
    auto slot = [&](int x, int y, int z) { return (static_cast<size_t>(z - z0) * g.ny + y) * g.nx + x; };
    for (int z = z0; z <= z1; ++z)
        for (int y = 0; y < g.ny; ++y)
            for (int x = 0; x < g.nx; ++x) {
                const size_t v = s.index(x, y, z);
                if (!s.occupancy[v] || s.normals[3 * v + 2] < kMinUp)
                    continue;
                bool free = true; // above the grid counts as free: nothing was seen there
                for (int k = 1; k <= room && z + k < g.nz && free; ++k)
                    free = !s.occupancy[s.index(x, y, z + k)];
                if (!free)
                    continue;
                at[slot(x, y, z)] = static_cast<int>(cand.size());
                cand.push_back({x, y, z});
            }
    std::vector<int> parent(cand.size());
    for (size_t i = 0; i < cand.size(); ++i)
        parent[i] = static_cast<int>(i);
    const int bridge = 1 + static_cast<int>(std::floor(kBridge / r + 1e-9)); // neighbours this many voxels away join
    for (size_t i = 0; i < cand.size(); ++i) {
        const Voxel &c = cand[i];
        for (int dz = -1; dz <= 1; ++dz)
            for (int dy = -bridge; dy <= bridge; ++dy)
                for (int dx = -bridge; dx <= bridge; ++dx) {
                    const int x = c.x + dx, y = c.y + dy, z = c.z + dz;
                    if (x < 0 || y < 0 || x >= g.nx || y >= g.ny || z < z0 || z > z1)
                        continue;
                    const int j = at[slot(x, y, z)];
                    if (j >= 0)
                        parent[root(parent, j)] = root(parent, static_cast<int>(i));
                }
    }
    // Each candidate's top: the highest surface point (afm_scene::surface,
    // the mean point of each occupied fine cell) in it, a finer height than
    // the voxel's centre.
    std::vector<float> top(cand.size(), -INFINITY);
    for (size_t i = 0; i + 2 < s.surface.size(); i += 3) {
        const float *p = &s.surface[i];
        const int x = s.cell_of(p[0], 0), y = s.cell_of(p[1], 1), z = s.cell_of(p[2], 2);
        if (x < 0 || y < 0 || x >= g.nx || y >= g.ny || z < z0 || z > z1)
            continue;
        const int c = at[slot(x, y, z)];
        if (c >= 0)
            top[c] = std::max(top[c], p[2]);
    }
    // Per patch: its voxels' (x, y) columns (a column counted once), the
    // bounding box and the mean height of their tops.
    struct Patch {
        std::vector<std::pair<int, int>> columns;
        int x0 = 1 << 30, x1 = -1, y0 = 1 << 30, y1 = -1;
        double zsum = 0;
        size_t n = 0;
    };
    std::vector<int> patch_of(cand.size(), -1);
    std::vector<Patch> patches;
    for (size_t i = 0; i < cand.size(); ++i) {
        const int rt = root(parent, static_cast<int>(i));
        if (patch_of[rt] < 0) {
            patch_of[rt] = static_cast<int>(patches.size());
            patches.emplace_back();
        }
        Patch &p = patches[patch_of[rt]];
        const Voxel &c = cand[i];
        p.columns.push_back({c.y, c.x});
        p.x0 = std::min(p.x0, c.x);
        p.x1 = std::max(p.x1, c.x);
        p.y0 = std::min(p.y0, c.y);
        p.y1 = std::max(p.y1, c.y);
        if (std::isfinite(top[i])) {
            p.zsum += top[i];
            ++p.n;
        }
    }
    std::vector<afm_seat_t> seats;
    for (Patch &p : patches) {
        std::sort(p.columns.begin(), p.columns.end());
        const size_t cols = static_cast<size_t>(std::unique(p.columns.begin(), p.columns.end()) - p.columns.begin());
        const double area = static_cast<double>(cols) * r * r;
        double width = 0, length = 0;
        extents(p.columns.data(), cols, r, width, length);
        if (p.n == 0 || area < kMinArea - 1e-9 || area > kMaxArea + 1e-9 || width < kMinWidth - 1e-9 ||
            width > kMaxWidth + 1e-9 || length > kMaxLength + 1e-9)
            continue;
        afm_seat_t seat{};
        seat.height = p.zsum / static_cast<double>(p.n) - g.floor_z;
        if (seat.height < kLowest || seat.height > kHighest)
            continue;
        seat.min[0] = g.origin[0] + p.x0 * r;
        seat.min[1] = g.origin[1] + p.y0 * r;
        seat.max[0] = g.origin[0] + (p.x1 + 1) * r;
        seat.max[1] = g.origin[1] + (p.y1 + 1) * r;
        seat.area = area;
        seats.push_back(seat);
    }
    std::sort(seats.begin(), seats.end(), [](const afm_seat_t &a, const afm_seat_t &b) {
        return std::tie(a.height, a.min[0], a.min[1]) < std::tie(b.height, b.min[0], b.min[1]);
    });
    return seats;
}

} // namespace scene
} // namespace afm

extern "C" size_t afm_scene_seats(const afm_scene_t *scene, const afm_seat_t **out) {
    if (!scene) {
        if (out)
            *out = nullptr;
        return 0;
    }
    if (out)
        *out = scene->seats.data();
    return scene->seats.size();
}
