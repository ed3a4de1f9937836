#pragma once
// The evaluation metrics of `motionstyle evaluate stylizer`, torch-free (Eigen only), so that they can
// be checked against answers worked out by hand.

#include <Eigen/Core>

#include <random>
#include <vector>

namespace ms::model {

// A mean over repeats and its 95% confidence half-width, 1.96 * std / sqrt(n) with the population
// standard deviation (ddof 0), as the paper reports. One value: a zero-width interval.
struct MeanCi {
    double mean = 0;
    double ci95 = 0;
};
MeanCi meanCi95(const std::vector<double>& values);

// The Frechet distance between Gaussians fitted to two sets of feature vectors (one row per sample,
// at least two rows each, the same columns): |mu1 - mu2|^2 + tr(S1 + S2 - 2 (S1 S2)^(1/2)), with
// unbiased covariances. The trace of the square root is taken as tr((A S2 A)^(1/2)), A = S1^(1/2),
// which is symmetric positive semi-definite: no complex intermediate, no retry with added jitter.
double frechetDistance(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b);
double frechetDistance(
    const Eigen::VectorXd& mu1, const Eigen::MatrixXd& s1, const Eigen::VectorXd& mu2, const Eigen::MatrixXd& s2);

// The angle (radians, 0 to pi) of the rotation that takes `a` to `b`.
double geodesicAngle(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b);

// Diversity of generated samples: the mean L2 distance between the rows of `pairs` pairs of distinct
// samples drawn with `rng` (never a sample with itself). Needs at least two rows.
double diversity(const Eigen::MatrixXf& samples, int pairs, std::mt19937_64& rng);

// The fraction of predictions equal to their target (0 for no items).
double accuracy(const std::vector<int>& predicted, const std::vector<int>& target);

} // namespace ms::model
