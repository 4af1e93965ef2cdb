// afm-eval's pieces shared between its files: the results it collects and
// the pictures it draws of them (plots.cpp).
#ifndef AFM_TOOLS_AFM_EVAL_EVAL_H
#define AFM_TOOLS_AFM_EVAL_EVAL_H

#include "afm/learn.h"

#include <string>
#include <vector>

namespace afm_eval {

// One point of the imbalance sweep, pooled over the folds that ran it.
struct SweepPoint {
    std::string learner;
    double log2_ratio = 0;   // log2(#neg/#pos) the learner trained at (mean over folds)
    bool full = false;       // the training set's own ratio
    int folds = 0;
    afm_eval_t counts{};  // pooled over the folds that ran it
};

// One cutting-plane iteration of one S-SVM training, with its model's F1 on
// the training, validation and test rooms (threshold 0).
struct CurveRow {
    int fold = 0;
    double c = 0;
    int iteration = 0;
    double objective = 0, slack = 0, violation = 0, loss = 0, norm = 0;
    double risk = 0, dual = 0, gap = 0, lambda = 0; // R(w), the QP's dual, J − dual, the step taken
    double train_f1 = 0, valid_f1 = 0, test_f1 = 0;
    double seconds = 0;
    int kept = 0;          // the iteration kept so far at this C (afm_train_iteration_t)
    bool selected = false;
};

// Draws F1 against log2(#neg/#pos), one line per learner, into path (PNG).
void plot_sweep(const std::string &affordance, const std::vector<SweepPoint> &points, const std::string &path);

// Draws the training curve of one S-SVM run (rows of one fold and C): F1 on
// training, validation and test rooms above; the objective J, the duality
// gap and the QP's slack below.
void plot_curve(const std::string &affordance, const std::vector<CurveRow> &rows, const std::string &path);

} // namespace afm_eval

#endif
