// One-dimensional density estimates for the naive Bayes learners (thesis
// §3.2.2–3.2.3): Silverman's rule-of-thumb bandwidth [37], a weighted
// Gaussian kernel density estimate tabulated on an even grid (eq. 3.12), and
// 1D k-means, which summarises the negatives of the flexible naive Bayes
// (§3.3.3). Pure functions; reentrant.
#ifndef AFM_SRC_LEARN_DENSITY1D_H
#define AFM_SRC_LEARN_DENSITY1D_H

#include <cstddef>
#include <vector>

namespace afm {
namespace learn {

// Values with weights (counts), sorted ascending by value.
struct Weighted1d {
    std::vector<double> v, w;
    double total() const;
};

// Sorts values and merges equal ones into one entry weighing their count.
Weighted1d compress_1d(std::vector<double> values);

// Weighted mean and standard deviation (maximum likelihood: divides by the
// total weight, as eq. 3.11 takes the class's variance). Zero weight gives 0, 0.
void mean_sd_1d(const Weighted1d &x, double *mean, double *sd);

// The weighted interquartile range (linear interpolation between order
// statistics as for unit weights).
double iqr_1d(const Weighted1d &x);

// Silverman's rule of thumb (Density Estimation, 1986, eq. 3.31):
// h = 0.9 · min(σ, IQR/1.34) · n^(−1/5), with σ alone when the IQR is 0 (a
// sample with more than half its mass on one value would otherwise get h = 0).
double silverman_bandwidth(double sd, double iqr, double n);

// 1D k-means: at most k centres (fewer when x has fewer distinct values, or
// clusters empty out) with the total weight of their clusters, ascending.
// With no more distinct values than k the centres are the values themselves
// (the optimum, zero error). Otherwise Lloyd's iterations on the sorted
// values, where a cluster is a run between midpoints of adjacent centres,
// from an initial split into k runs of equally many distinct values;
// deterministic. Stops when no run changes or after max_iterations.
Weighted1d kmeans_1d(const Weighted1d &x, size_t k, int max_iterations = 100);

// The weighted Gaussian KDE p(v) = Σ w_i φ((v − c_i)/h)/h / Σ w_i (eq. 3.12)
// at the n ≥ 2 nodes lo + j·(hi − lo)/(n − 1), hi > lo. Kernels are linearly
// binned onto a grid at most h/8 fine (the binned KDE of Wand, JCGS 1994;
// relative error ≲ 0.2 % near the data) and cut at 5h, so the cost per node
// is bounded whatever the number of kernels; the density is exactly 0 more
// than ≈5h from every centre.
std::vector<double> kde_grid_1d(const Weighted1d &c, double h, double lo, double hi, int n);

} // namespace learn
} // namespace afm

#endif
