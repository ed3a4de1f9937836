#pragma once
// The evaluation's second judge, torch-free (Eigen only): a classifier of another family than the
// convolutional networks of model/classifier.h, so that the stylizer figures do not rest on one
// network a generator could learn to fool.
//
// Features: statistics over the clip of hand-made kinematic quantities read from the feature rows
// (model/features.h), all heading-free:
//   per joint: height above the floor (ric y: mean, std, 10th and 90th percentile), speed relative to
//   the root (|vel| in cm/s: mean, std, 90th percentile), the angle of its local rotation against its
//   parent (the hips: against upright facing the heading; mean, std, 10th and 90th percentile), its
//   sideways and forward offset from the root (ric x and z: mean and std each);
//   the root: horizontal speed (mean, std, 10th and 90th percentile) and turning rate |omega| (mean,
//   std).
// Model: multinomial logistic regression with an L2 penalty on the weights (not the biases) on
// features standardised with the training set's mean and standard deviation, fitted by L-BFGS from
// zero weights: deterministic.
// Training windows: every training clip and its mirror (the lateral actions' labels swapped, as the
// neural classifiers' mirroredLabel does) cut into windows of `window` rows every `stride` rows (a
// clip shorter than the window is one window), as the evaluation judges crops of that length.

#include "model/classifier.h"
#include "model/dataset.h"

#include "io/error.h"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace ms::model {

// Length of kinematicFeatures(): 21 joints x (4 height + 3 speed + 4 angle + 4 offset) + 6 root.
inline constexpr int kKinematicFeatureDim = kJoints * 15 + 6;

// The kinematic statistics of raw feature rows (rows x kFeatureDim, row-major; at least one row).
Eigen::VectorXd kinematicFeatures(const float* rows, int rowCount);

struct SoftmaxRegressionOptions {
    double l2 = 1e-3; // penalty (l2 / 2) |W|^2 added to the mean cross-entropy
    int maxIterations = 400;
    double gradientTolerance = 1e-6; // stop when the gradient's largest entry is below this
};

// Multinomial logistic regression on standardised inputs.
class SoftmaxRegression
{
public:
    // x: one sample per row; y: class index per row, in [0, classes). Every class needs a sample.
    static Result<SoftmaxRegression> fit(
        const Eigen::MatrixXd& x, const std::vector<int>& y, int classes, const SoftmaxRegressionOptions& options = {});
    int classes() const { return int(m_bias.size()); }
    Eigen::VectorXd probabilities(const Eigen::VectorXd& x) const;
    int predict(const Eigen::VectorXd& x) const;
    int iterations() const { return m_iterations; }

private:
    Eigen::VectorXd m_mean, m_scale; // standardisation
    Eigen::MatrixXd m_weights; // classes x dim
    Eigen::VectorXd m_bias;
    int m_iterations = 0;
};

struct KinematicJudgeOptions {
    int window = 160; // rows of a training window (the evaluation's crop)
    int stride = 80;
    bool mirrors = true;
    SoftmaxRegressionOptions regression;
};

// What the judge was trained and checked on.
struct KinematicJudgeReport {
    int trainWindows = 0, testWindows = 0;
    double trainAccuracy = 0;
    double testAccuracy = 0; // on the test clips' windows (mirrors included): real motion, the ceiling
    int iterations = 0;
    double seconds = 0;
};

class KinematicJudge
{
public:
    // Trains on `train` (every clip labelled for `target` with one of `labels`) and measures on
    // `test` (may be empty). The labels are the neural classifier's, in its order, so that both judges
    // speak of the same classes.
    static Result<KinematicJudge> train(ClassifierTarget target, const std::vector<std::string>& labels,
        const std::vector<const FeatureClip*>& train, const std::vector<const FeatureClip*>& test,
        const KinematicJudgeOptions& options = {});

    ClassifierTarget target() const { return m_target; }
    const std::vector<std::string>& labels() const { return m_labels; }
    int labelIndex(const std::string& name) const; // -1 if unknown
    const KinematicJudgeReport& report() const { return m_report; }

    // The predicted label index of raw feature rows.
    int classify(const float* rows, int rowCount) const;

private:
    ClassifierTarget m_target = ClassifierTarget::Style;
    std::vector<std::string> m_labels;
    SoftmaxRegression m_model;
    KinematicJudgeReport m_report;
};

} // namespace ms::model
