// The viewpoint likelihood of eq. 6.4 (thesis §6.2.1.2): every skeleton's
// view Gaussian (eq. 6.1–6.3) summed with its affordance probability as
// weight, over (x, y, θ), reduced to the best θ per cell.
//
// The sum is accumulated tile by tile (32 × 32 cells × n_theta headings in
// doubles, skeletons in input order), so memory stays small on any grid and
// the result does not depend on anything but the inputs.
#include "afm/search.h"

#include "common/internal.h"
#include "plan/planner_impl.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kTile = 32;

// a − 2π·round: into [−π, π).
double wrap(double a) { return a - 2 * kPi * std::floor((a + kPi) / (2 * kPi)); }

struct Model {
    double inv[9];   // Σ_s⁻¹
    double norm;     // (2π)^(−3/2)·det(Σ_s)^(−1/2); rotation keeps the determinant
    double sxy[3];   // Σ_s's x–y block: xx, xy, yy (for the bounding boxes)
};

// Checks Σ_s and inverts it through its Cholesky factor.
Model make_model(const afm_search_params_t &p) {
    const double *c = p.cov;
    for (int i = 0; i < 9; ++i)
        if (!std::isfinite(c[i]))
            afm::fail(AFM_EINVAL, "object search: covariance entry %d is not finite", i);
    for (int i = 0; i < 3; ++i)
        for (int j = i + 1; j < 3; ++j)
            if (std::fabs(c[3 * i + j] - c[3 * j + i]) > 1e-12 * (std::fabs(c[3 * i + j]) + std::fabs(c[3 * j + i])))
                afm::fail(AFM_EINVAL, "object search: the covariance is not symmetric (entries %d,%d and %d,%d)", i,
                          j, j, i);
    // Cholesky: Σ = L·Lᵀ.
    double L[9] = {0};
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j <= i; ++j) {
            double s = c[3 * i + j];
            for (int k = 0; k < j; ++k)
                s -= L[3 * i + k] * L[3 * j + k];
            if (i == j) {
                if (!(s > 0))
                    afm::fail(AFM_EINVAL, "object search: the covariance is not positive definite");
                L[3 * i + i] = std::sqrt(s);
            } else {
                L[3 * i + j] = s / L[3 * j + j];
            }
        }
    // Σ⁻¹ = L⁻ᵀ·L⁻¹, from L⁻¹ by forward substitution.
    double Li[9] = {0};
    for (int i = 0; i < 3; ++i) {
        Li[3 * i + i] = 1.0 / L[3 * i + i];
        for (int j = 0; j < i; ++j) {
            double s = 0;
            for (int k = j; k < i; ++k)
                s += L[3 * i + k] * Li[3 * k + j];
            Li[3 * i + j] = -s / L[3 * i + i];
        }
    }
    Model m;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            double s = 0;
            for (int k = 0; k < 3; ++k)
                s += Li[3 * k + i] * Li[3 * k + j];
            m.inv[3 * i + j] = s;
        }
    const double det = L[0] * L[0] * L[4] * L[4] * L[8] * L[8];
    m.norm = 1.0 / (std::pow(2 * kPi, 1.5) * std::sqrt(det));
    m.sxy[0] = c[0];
    m.sxy[1] = c[1];
    m.sxy[2] = c[4];
    return m;
}

void check_params(const afm_search_params_t &p) {
    for (int i = 0; i < 3; ++i)
        if (!std::isfinite(p.mu[i]) || std::fabs(p.mu[i]) > 1e3)
            afm::fail(AFM_EINVAL, "object search: mu[%d] = %g, expected a finite value within ±1000", i, p.mu[i]);
    if (p.n_theta < 1 || p.n_theta > 3600)
        afm::fail(AFM_EINVAL, "object search: n_theta = %d, expected 1..3600", p.n_theta);
    if (!(p.cutoff > 0) || !(p.cutoff <= 20))
        afm::fail(AFM_EINVAL, "object search: cutoff = %g, expected a value in (0, 20]", p.cutoff);
    if (!std::isfinite(p.min_probability))
        afm::fail(AFM_EINVAL, "object search: min_probability is not finite");
}

// One skeleton's Gaussian in the map frame and its cell box.
struct Term {
    double mx, my, mt;   // mean (eq. 6.2)
    double c, s;         // cos, sin of the skeleton's heading (B of eq. 6.3)
    double weight;       // P(a_k | x_k)·norm
    int x0, x1, y0, y1;  // cells the cutoff ellipse can reach (inclusive), clamped
};

} // namespace

extern "C" int afm_search_likelihood(const afm_map_skeleton_t *skeletons, size_t n, const afm_grid_t *obstacles,
                                     const afm_search_params_t *params, afm_grid_t *likelihood,
                                     afm_grid_t *heading) {
    return afm::guard([&] {
        afm::plan::check_grid(obstacles, "obstacle");
        if (!likelihood || (n > 0 && !skeletons))
            afm::fail(AFM_EINVAL, "afm_search_likelihood: NULL argument");
        if (likelihood == heading)
            afm::fail(AFM_EINVAL, "afm_search_likelihood: likelihood and heading are the same grid");
        afm_search_params_t p;
        afm_search_params_default(&p);
        if (params)
            p = *params;
        check_params(p);
        const Model M = make_model(p);
        const afm_grid_t &G = *obstacles;
        const double res = G.resolution, c2 = p.cutoff * p.cutoff;

        std::vector<Term> terms;
        for (size_t k = 0; k < n; ++k) {
            const afm_map_skeleton_t &sk = skeletons[k];
            if (!std::isfinite(sk.x) || !std::isfinite(sk.y) || !std::isfinite(sk.theta) ||
                !std::isfinite(sk.probability))
                afm::fail(AFM_EINVAL, "object search: skeleton %zu has a non-finite pose or probability", k);
            if (double(sk.probability) < p.min_probability || !(sk.probability > 0))
                continue;
            Term t;
            t.c = std::cos(double(sk.theta));
            t.s = std::sin(double(sk.theta));
            t.mx = sk.x + t.c * p.mu[0] - t.s * p.mu[1];
            t.my = sk.y + t.s * p.mu[0] + t.c * p.mu[1];
            t.mt = double(sk.theta) + p.mu[2];
            t.weight = double(sk.probability) * M.norm;
            // The x–y block of B·Σ·Bᵀ bounds the ellipse's extent.
            const double a = M.sxy[0], b = M.sxy[1], d = M.sxy[2];
            const double vxx = t.c * t.c * a - 2 * t.c * t.s * b + t.s * t.s * d;
            const double vyy = t.s * t.s * a + 2 * t.c * t.s * b + t.c * t.c * d;
            const double ex = p.cutoff * std::sqrt(vxx), ey = p.cutoff * std::sqrt(vyy);
            auto idx = [](double v, int lim) { return int(std::min(double(lim), std::max(-1.0, std::floor(v)))); };
            t.x0 = std::max(0, idx((t.mx - ex - G.origin_x) / res, G.nx));
            t.x1 = std::min(G.nx - 1, idx((t.mx + ex - G.origin_x) / res, G.nx));
            t.y0 = std::max(0, idx((t.my - ey - G.origin_y) / res, G.ny));
            t.y1 = std::min(G.ny - 1, idx((t.my + ey - G.origin_y) / res, G.ny));
            if (t.x0 > t.x1 || t.y0 > t.y1)
                continue;
            terms.push_back(t);
        }

        // Which terms reach which tile.
        const int tnx = (G.nx + kTile - 1) / kTile, tny = (G.ny + kTile - 1) / kTile;
        std::vector<std::vector<uint32_t>> tiles(size_t(tnx) * size_t(tny));
        for (size_t k = 0; k < terms.size(); ++k)
            for (int ty = terms[k].y0 / kTile; ty <= terms[k].y1 / kTile; ++ty)
                for (int tx = terms[k].x0 / kTile; tx <= terms[k].x1 / kTile; ++tx)
                    tiles[size_t(ty) * size_t(tnx) + size_t(tx)].push_back(uint32_t(k));

        afm_grid_t L{}, H{};
        afm::plan::create_like(G, 0.0f, &L);
        try {
            if (heading)
                afm::plan::create_like(G, 0.0f, &H);
            const int nt = p.n_theta;
            std::vector<double> theta(static_cast<size_t>(nt));
            for (int i = 0; i < nt; ++i)
                theta[size_t(i)] = 2 * kPi * i / nt;
            const double *I = M.inv;
            std::vector<double> acc(size_t(kTile) * kTile * size_t(nt));
            for (int ty = 0; ty < tny; ++ty)
                for (int tx = 0; tx < tnx; ++tx) {
                    const std::vector<uint32_t> &list = tiles[size_t(ty) * size_t(tnx) + size_t(tx)];
                    if (list.empty())
                        continue;
                    const int cx0 = tx * kTile, cy0 = ty * kTile;
                    const int cx1 = std::min(G.nx, cx0 + kTile) - 1, cy1 = std::min(G.ny, cy0 + kTile) - 1;
                    std::fill(acc.begin(), acc.end(), 0.0);
                    for (uint32_t k : list) {
                        const Term &t = terms[k];
                        for (int iy = std::max(cy0, t.y0); iy <= std::min(cy1, t.y1); ++iy)
                            for (int ix = std::max(cx0, t.x0); ix <= std::min(cx1, t.x1); ++ix) {
                                if (!afm::plan::cell_free(G.cells[size_t(iy) * size_t(G.nx) + size_t(ix)]))
                                    continue;
                                // The offset in the skeleton's frame (Bᵀ·d).
                                const double dx = G.origin_x + (ix + 0.5) * res - t.mx;
                                const double dy = G.origin_y + (iy + 0.5) * res - t.my;
                                const double ex = t.c * dx + t.s * dy, ey = -t.s * dx + t.c * dy;
                                // q(e_θ) = qa + qb·e_θ + qc·e_θ², whose minimum over
                                // e_θ is the marginal distance of (ex, ey).
                                const double qa = I[0] * ex * ex + 2 * I[1] * ex * ey + I[4] * ey * ey;
                                const double qb = 2 * (I[2] * ex + I[5] * ey), qc = I[8];
                                if (qa - qb * qb / (4 * qc) > c2)
                                    continue;
                                double *cell = &acc[(size_t(iy - cy0) * kTile + size_t(ix - cx0)) * size_t(nt)];
                                for (int i = 0; i < nt; ++i) {
                                    const double et = wrap(theta[size_t(i)] - t.mt);
                                    const double q = qa + qb * et + qc * et * et;
                                    if (q <= c2)
                                        cell[i] += t.weight * std::exp(-0.5 * q);
                                }
                            }
                    }
                    for (int iy = cy0; iy <= cy1; ++iy)
                        for (int ix = cx0; ix <= cx1; ++ix) {
                            const double *cell = &acc[(size_t(iy - cy0) * kTile + size_t(ix - cx0)) * size_t(nt)];
                            int best = 0;
                            for (int i = 1; i < nt; ++i)
                                if (cell[i] > cell[best])
                                    best = i;
                            const size_t gi = size_t(iy) * size_t(G.nx) + size_t(ix);
                            L.cells[gi] = float(cell[best]);
                            if (heading)
                                H.cells[gi] = cell[best] > 0 ? float(theta[size_t(best)]) : 0.0f;
                        }
                }
        } catch (...) {
            afm_grid_free(&L);
            afm_grid_free(&H);
            throw;
        }
        *likelihood = L;
        if (heading)
            *heading = H;
    });
}
