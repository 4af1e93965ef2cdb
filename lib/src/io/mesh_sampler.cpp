// Area-uniform sampling of triangle meshes (see mesh_sampler.h).
#include "io/mesh_sampler.h"

#include "common/internal.h"
#include "common/splitmix64.h"

#include <algorithm>
#include <cfloat>
#include <cmath>

namespace afm {
namespace io {
namespace {

struct Tri {
    double a[3], e1[3], e2[3]; // corner a and the edges b - a, c - a
    double n[3];               // unit normal by the winding a, b, c
    double area;
};

// Fills t for triangle k; returns false for a face to skip (a non-finite
// corner or zero area, whose normal is undefined).
bool make_tri(const std::vector<double> &v, const uint32_t *idx, Tri &t) {
    const double *a = &v[3 * size_t(idx[0])], *b = &v[3 * size_t(idx[1])], *c = &v[3 * size_t(idx[2])];
    for (int i = 0; i < 3; ++i) {
        // Samples are convex combinations of the corners, so corners that
        // fit in a float keep every sample finite once stored as float.
        if (!(std::fabs(a[i]) <= FLT_MAX && std::fabs(b[i]) <= FLT_MAX && std::fabs(c[i]) <= FLT_MAX))
            return false;
        t.a[i] = a[i];
        t.e1[i] = b[i] - a[i];
        t.e2[i] = c[i] - a[i];
    }
    double cx = t.e1[1] * t.e2[2] - t.e1[2] * t.e2[1];
    double cy = t.e1[2] * t.e2[0] - t.e1[0] * t.e2[2];
    double cz = t.e1[0] * t.e2[1] - t.e1[1] * t.e2[0];
    double len = std::sqrt(cx * cx + cy * cy + cz * cz);
    if (!std::isfinite(len) || !(len > 0))
        return false; // NaN/inf corners make len non-finite too
    t.n[0] = cx / len, t.n[1] = cy / len, t.n[2] = cz / len;
    if (!std::isfinite(t.n[0]) || !std::isfinite(t.n[1]) || !std::isfinite(t.n[2]))
        return false;
    t.area = 0.5 * len;
    return true;
}

} // namespace

uint32_t face_label(const std::vector<uint32_t> &vlabels, const int64_t *idx, size_t n) {
    const uint32_t a = vlabels[static_cast<size_t>(idx[0])];
    if (n < 3)
        return a;
    const uint32_t b = vlabels[static_cast<size_t>(idx[1])], c = vlabels[static_cast<size_t>(idx[2])];
    if (n == 3) // the common case, without allocating
        return a == b || a == c ? a : b == c ? b : a;
    // Polygons: count by sorting a copy (a hostile face may list thousands
    // of vertices, so no quadratic scan), then take the first vertex whose
    // label has the top count.
    std::vector<uint32_t> sorted(n);
    for (size_t i = 0; i < n; ++i)
        sorted[i] = vlabels[static_cast<size_t>(idx[i])];
    std::sort(sorted.begin(), sorted.end());
    size_t best = 0;
    for (size_t i = 0; i < n;) {
        size_t j = i;
        while (j < n && sorted[j] == sorted[i])
            ++j;
        best = std::max(best, j - i);
        i = j;
    }
    for (size_t i = 0; i < n; ++i) {
        const uint32_t l = vlabels[static_cast<size_t>(idx[i])];
        auto range = std::equal_range(sorted.begin(), sorted.end(), l);
        if (static_cast<size_t>(range.second - range.first) == best)
            return l;
    }
    return a; // not reached: some label has the top count
}

void sample_mesh(const std::vector<double> &v, const std::vector<uint32_t> &tri, const afm_load_params_t &p,
                 const std::string &name, afm_cloud &out, const std::vector<uint32_t> &tri_labels) {
    const double inv_s2 = 1.0 / (p.mesh_sample_spacing * p.mesh_sample_spacing);
    const size_t ntri = tri.size() / 3;

    // First pass: the expected number of samples, to refuse a mesh over the
    // limit before allocating anything and to reserve the right amount.
    double expected = 0;
    Tri t;
    for (size_t k = 0; k < ntri; ++k)
        if (make_tri(v, &tri[3 * k], t))
            expected += t.area * inv_s2;
    if (!(expected <= static_cast<double>(p.max_points)))
        fail(AFM_ERANGE, "%s: the mesh would give about %.3g points at spacing %g m, more than max_points = %llu",
             name.c_str(), expected, p.mesh_sample_spacing, static_cast<unsigned long long>(p.max_points));

    // 1% + 64 slack covers the binomial spread of the stochastic remainders.
    size_t cap = static_cast<size_t>(expected * 1.01) + 64;
    if (cap > p.max_points)
        cap = static_cast<size_t>(p.max_points);
    const bool labelled = !tri_labels.empty();
    std::vector<float> xyz, nrm;
    std::vector<uint32_t> lab;
    xyz.reserve(3 * cap);
    nrm.reserve(3 * cap);
    if (labelled)
        lab.reserve(cap);

    afm::SplitMix64 rng(p.seed); // the same points on every machine
    size_t skipped = 0;
    for (size_t k = 0; k < ntri; ++k) {
        if (!make_tri(v, &tri[3 * k], t)) {
            ++skipped;
            continue;
        }
        double e = t.area * inv_s2;
        double whole = std::floor(e);
        uint64_t n = static_cast<uint64_t>(whole) + (rng.uniform() < e - whole ? 1 : 0);
        if (n > p.max_points - xyz.size() / 3)
            fail(AFM_ERANGE, "%s: the mesh gives more than max_points = %llu points at spacing %g m", name.c_str(),
                 static_cast<unsigned long long>(p.max_points), p.mesh_sample_spacing);
        for (uint64_t i = 0; i < n; ++i) {
            // Uniform on the triangle: P = A + s(1-r2) E1 + s r2 E2 with
            // s = sqrt(r1) (Osada et al., "Shape distributions", ACM TOG 2002, §4.2).
            double s = std::sqrt(rng.uniform()), r2 = rng.uniform();
            double u = s * (1 - r2), w = s * r2;
            for (int j = 0; j < 3; ++j) {
                xyz.push_back(static_cast<float>(t.a[j] + u * t.e1[j] + w * t.e2[j]));
                nrm.push_back(static_cast<float>(t.n[j]));
            }
            if (labelled)
                lab.push_back(tri_labels[k]);
        }
    }
    if (xyz.empty())
        fail(AFM_EEMPTY, "%s: the mesh's %zu faces give no sample at spacing %g m (%zu degenerate or non-finite)",
             name.c_str(), ntri, p.mesh_sample_spacing, skipped);
    if (skipped > 0)
        log(AFM_LOG_DEBUG, "%s: skipped %zu degenerate or non-finite faces", name.c_str(), skipped);
    out.xyz.swap(xyz);
    out.normals.swap(nrm);
    out.labels.swap(lab);
}

} // namespace io
} // namespace afm
