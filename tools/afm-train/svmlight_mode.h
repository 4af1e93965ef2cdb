// afm-train --svmlight: the S-SVM for F1 on an SVM-light file instead of
// rooms (afm/learn.h, afm_ssvm_train_matrix), with SVM^perf's -c, -e, --b.
#ifndef AFM_TOOLS_AFM_TRAIN_SVMLIGHT_MODE_H
#define AFM_TOOLS_AFM_TRAIN_SVMLIGHT_MODE_H

#include <string>

struct SvmlightOptions {
    std::string train, valid, out; // valid may be empty
    double c = 0.01, epsilon = 0.1, bias = 1.0;
    int max_iterations = 1000, threads = 0;
    bool quiet = false;
};

// Trains, tunes the threshold on valid when given, writes out. Returns the
// exit status (0, or 1 with the reason on stderr).
int run_svmlight(const SvmlightOptions &o);

#endif
