// C by cross-validation over scenes (ssvm_cv.h).
#include "learn/ssvm_cv.h"

#include "common/internal.h"

namespace afm {
namespace learn {

std::vector<std::vector<size_t>> round_robin_folds(size_t n, int k) {
    std::vector<std::vector<size_t>> f(k > 0 ? static_cast<size_t>(k) : 0);
    for (size_t i = 0; i < n && k > 0; ++i)
        f[i % static_cast<size_t>(k)].push_back(i);
    return f;
}

SsvmCvResult select_ssvm_c(const Dataset &d, int k, const std::vector<double> &cs, const SsvmParams &p,
                           const std::function<void(const std::string &)> &progress) {
    if (cs.empty())
        fail(AFM_EINVAL, "ssvm cross-validation: no C to try");
    if (k < 2 || static_cast<size_t>(k) > d.size())
        fail(AFM_EINVAL, "ssvm cross-validation: %d folds over %zu scenes (need 2 <= k <= scenes)", k, d.size());
    const std::vector<std::vector<size_t>> folds = round_robin_folds(d.size(), k);
    SsvmCvResult out;
    for (double c : cs) {
        SsvmCvPoint pt;
        pt.c = c;
        for (int f = 0; f < k; ++f) {
            std::vector<size_t> rest;
            for (int g = 0; g < k; ++g)
                if (g != f)
                    rest.insert(rest.end(), folds[g].begin(), folds[g].end());
            const Dataset tr = d.subset(rest), va = d.subset(folds[f]);
            SsvmCvFold fr;
            if (tr.positives() > 0) {
                SsvmParams q = p;
                q.c = c;
                const SsvmResult r = train_ssvm(tr, va, q);
                const SsvmIteration &b = r.history[r.best];
                fr.held_out = b.valid;
                fr.iteration = b.iteration;
                fr.iterations = static_cast<int>(r.history.size());
                fr.slack = b.slack;
                fr.norm = b.norm;
                for (const SsvmIteration &it : r.history)
                    fr.slack_ever_positive = fr.slack_ever_positive || it.slack > 1e-9;
            }
            pt.pooled += fr.held_out;
            if (progress)
                progress(format("C %g fold %d: held-out F1 %.3f at iteration %d of %d, slack %.4f%s, |w-w0| %.4g", c,
                                f, fr.held_out.f1(), fr.iteration, fr.iterations, fr.slack,
                                fr.slack_ever_positive ? "" : " (zero at every iteration: C does not bind)", fr.norm));
            pt.folds.push_back(fr);
        }
        if (progress)
            progress(format("C %g: pooled held-out F1 %.3f", c, pt.f1()));
        out.points.push_back(std::move(pt));
    }
    for (size_t i = 1; i < out.points.size(); ++i) {
        const SsvmCvPoint &a = out.points[i], &b = out.points[out.best];
        if (a.f1() > b.f1() || (a.f1() == b.f1() && a.c < b.c))
            out.best = i;
    }
    return out;
}

} // namespace learn
} // namespace afm
