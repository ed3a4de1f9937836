#include "model/metrics.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>

namespace ms::model {

MeanCi meanCi95(const std::vector<double>& values)
{
    MeanCi r;
    if (values.empty())
        return r;
    const double n = double(values.size());
    for (double v : values)
        r.mean += v / n;
    double var = 0;
    for (double v : values)
        var += (v - r.mean) * (v - r.mean) / n;
    r.ci95 = 1.96 * std::sqrt(var) / std::sqrt(n);
    return r;
}

namespace {

// The symmetric square root of a symmetric positive semi-definite matrix (negative round-off
// eigenvalues clamped to zero).
Eigen::MatrixXd symmetricSqrt(const Eigen::MatrixXd& m)
{
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(m);
    const Eigen::VectorXd root = es.eigenvalues().cwiseMax(0.0).cwiseSqrt();
    return es.eigenvectors() * root.asDiagonal() * es.eigenvectors().transpose();
}

void moments(const Eigen::MatrixXd& x, Eigen::VectorXd& mu, Eigen::MatrixXd& cov)
{
    mu = x.colwise().mean().transpose();
    const Eigen::MatrixXd centred = x.rowwise() - mu.transpose();
    cov = centred.transpose() * centred / double(std::max<Eigen::Index>(1, x.rows() - 1));
}

} // namespace

double frechetDistance(
    const Eigen::VectorXd& mu1, const Eigen::MatrixXd& s1, const Eigen::VectorXd& mu2, const Eigen::MatrixXd& s2)
{
    const Eigen::MatrixXd a = symmetricSqrt(s1);
    const Eigen::MatrixXd m = a * s2 * a;
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (m + m.transpose()), Eigen::EigenvaluesOnly);
    const double traceRoot = es.eigenvalues().cwiseMax(0.0).cwiseSqrt().sum();
    return std::max(0.0, (mu1 - mu2).squaredNorm() + s1.trace() + s2.trace() - 2.0 * traceRoot);
}

double frechetDistance(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b)
{
    Eigen::VectorXd mu1, mu2;
    Eigen::MatrixXd s1, s2;
    moments(a, mu1, s1);
    moments(b, mu2, s2);
    if (b.rows() - 1 >= b.cols())
        return frechetDistance(mu1, s1, mu2, s2);
    // Fewer samples than dimensions (512-D embeddings of a few hundred clips): with S2 = Y^T Y,
    // Y = (b - mu2) / sqrt(n - 1), the non-zero eigenvalues of S1 S2 are those of the small symmetric
    // Y S1 Y^T, so tr (S1 S2)^(1/2) comes from an n x n problem instead of a D x D one.
    const Eigen::MatrixXd y
        = (b.rowwise() - mu2.transpose()) / std::sqrt(double(std::max<Eigen::Index>(1, b.rows() - 1)));
    const Eigen::MatrixXd m = y * s1 * y.transpose();
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (m + m.transpose()), Eigen::EigenvaluesOnly);
    const double traceRoot = es.eigenvalues().cwiseMax(0.0).cwiseSqrt().sum();
    return std::max(0.0, (mu1 - mu2).squaredNorm() + s1.trace() + s2.trace() - 2.0 * traceRoot);
}

double geodesicAngle(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b)
{
    const double c = std::clamp(((a.transpose() * b).trace() - 1.0) / 2.0, -1.0, 1.0);
    return std::acos(c);
}

double diversity(const Eigen::MatrixXf& samples, int pairs, std::mt19937_64& rng)
{
    const int n = int(samples.rows());
    if (n < 2 || pairs < 1)
        return 0;
    std::uniform_int_distribution<int> first(0, n - 1), other(0, n - 2);
    double sum = 0;
    for (int p = 0; p < pairs; ++p) {
        const int i = first(rng);
        int j = other(rng);
        if (j >= i)
            ++j; // uniform over the samples other than i
        sum += double((samples.row(i) - samples.row(j)).norm());
    }
    return sum / pairs;
}

double accuracy(const std::vector<int>& predicted, const std::vector<int>& target)
{
    const std::size_t n = std::min(predicted.size(), target.size());
    if (n == 0)
        return 0;
    std::size_t hits = 0;
    for (std::size_t i = 0; i < n; ++i)
        hits += predicted[i] == target[i] ? 1 : 0;
    return double(hits) / double(n);
}

} // namespace ms::model
