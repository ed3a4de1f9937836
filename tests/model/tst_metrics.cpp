// The evaluation metrics on hand-made inputs whose answers are worked out by hand.

#include "model/metrics.h"

#include <Eigen/Geometry>
#include <QtTest>

#include <cmath>
#include <random>

using namespace ms::model;

class TestMetrics : public QObject
{
    Q_OBJECT

private slots:
    void confidenceIntervalOfConstantsHasZeroWidth();
    void confidenceIntervalByHand();
    void frechetOfIdenticalSetsIsZero();
    void frechetOfKnownGaussiansMatchesTheClosedForm();
    void frechetOfSamplesApproachesTheClosedForm();
    void frechetWithFewerSamplesThanDimensions();
    void geodesicOfKnownRotations();
    void diversityOfIdenticalSamplesIsZero();
    void diversityNeverPairsASampleWithItself();
    void accuracyCountsHits();
};

void TestMetrics::confidenceIntervalOfConstantsHasZeroWidth()
{
    const MeanCi r = meanCi95({ 0.25, 0.25, 0.25, 0.25, 0.25 });
    QCOMPARE(r.mean, 0.25);
    QCOMPARE(r.ci95, 0.0);
    QCOMPARE(meanCi95({ 7.0 }).ci95, 0.0);
}

void TestMetrics::confidenceIntervalByHand()
{
    // 1, 2, 3, 4: mean 2.5, population variance (2.25 + 0.25 + 0.25 + 2.25) / 4 = 1.25.
    const MeanCi r = meanCi95({ 1, 2, 3, 4 });
    QCOMPARE(r.mean, 2.5);
    QVERIFY(std::abs(r.ci95 - 1.96 * std::sqrt(1.25) / 2.0) < 1e-12);
}

void TestMetrics::frechetOfIdenticalSetsIsZero()
{
    std::mt19937_64 rng(3);
    std::normal_distribution<double> n;
    Eigen::MatrixXd a(200, 16);
    for (Eigen::Index i = 0; i < a.size(); ++i)
        a.data()[i] = n(rng);
    QVERIFY(std::abs(frechetDistance(a, a)) < 1e-9);
}

void TestMetrics::frechetOfKnownGaussiansMatchesTheClosedForm()
{
    // Diagonal: |(1, 2)|^2 = 5, traces 5 and 10, tr sqrt(S1 S2) = sqrt(9) + sqrt(4) = 5: 5 + 15 - 10 = 10.
    Eigen::Vector2d mu1(0, 0), mu2(1, 2);
    Eigen::Matrix2d s1 = Eigen::Vector2d(1, 4).asDiagonal(), s2 = Eigen::Vector2d(9, 1).asDiagonal();
    QVERIFY(std::abs(frechetDistance(mu1, s1, mu2, s2) - 10.0) < 1e-9);
    // S1 = I and S2 a rotated diag(4, 1): tr sqrt(S2) = 2 + 1, so FID = 0 + 2 + 5 - 6 = 1 for equal means.
    const Eigen::Matrix2d r = Eigen::Rotation2Dd(0.6).toRotationMatrix();
    const Eigen::Matrix2d rotated = r * Eigen::Vector2d(4, 1).asDiagonal() * r.transpose();
    QVERIFY(std::abs(frechetDistance(mu1, Eigen::Matrix2d::Identity(), mu1, rotated) - 1.0) < 1e-9);
    // Symmetric in its arguments.
    QVERIFY(std::abs(frechetDistance(mu1, rotated, mu2, s1) - frechetDistance(mu2, s1, mu1, rotated)) < 1e-9);
}

void TestMetrics::frechetOfSamplesApproachesTheClosedForm()
{
    // Samples of N((0, 0), diag(1, 4)) and N((1, 2), diag(9, 1)): about 10 (the closed form above).
    std::mt19937_64 rng(11);
    std::normal_distribution<double> n;
    const int count = 40000;
    Eigen::MatrixXd a(count, 2), b(count, 2);
    for (int i = 0; i < count; ++i) {
        a.row(i) << n(rng), 2 * n(rng);
        b.row(i) << 1 + 3 * n(rng), 2 + n(rng);
    }
    const double fid = frechetDistance(a, b);
    QVERIFY2(std::abs(fid - 10.0) < 0.3, std::to_string(fid).c_str());
}

void TestMetrics::frechetWithFewerSamplesThanDimensions()
{
    // 12 samples in 40-D and the same samples shifted by c: equal covariances, so FID = |c|^2 exactly.
    std::mt19937_64 rng(7);
    std::normal_distribution<double> n;
    Eigen::MatrixXd a(12, 40);
    for (Eigen::Index i = 0; i < a.size(); ++i)
        a.data()[i] = n(rng);
    Eigen::RowVectorXd c = Eigen::RowVectorXd::LinSpaced(40, -0.5, 0.5);
    const Eigen::MatrixXd b = a.rowwise() + c;
    QVERIFY2(std::abs(frechetDistance(a, b) - c.squaredNorm()) < 1e-8, std::to_string(frechetDistance(a, b)).c_str());
    // Against the D x D route through the moments, on two different sets.
    Eigen::MatrixXd d(9, 40);
    for (Eigen::Index i = 0; i < d.size(); ++i)
        d.data()[i] = 2 * n(rng) + 1;
    auto moments = [](const Eigen::MatrixXd& x, Eigen::VectorXd& mu, Eigen::MatrixXd& cov) {
        mu = x.colwise().mean().transpose();
        const Eigen::MatrixXd centred = x.rowwise() - mu.transpose();
        cov = centred.transpose() * centred / double(x.rows() - 1);
    };
    Eigen::VectorXd m1, m2;
    Eigen::MatrixXd s1, s2;
    moments(a, m1, s1);
    moments(d, m2, s2);
    // The D x D route takes square roots of eigenvalues that are zero up to round-off (about 1e-8
    // each here), so it agrees to about 1e-6 of the distance, not to the last digits.
    const double small = frechetDistance(a, d), large = frechetDistance(m1, s1, m2, s2);
    QVERIFY2(std::abs(small - large) < 1e-5 * large, (std::to_string(small) + " vs " + std::to_string(large)).c_str());
}

void TestMetrics::geodesicOfKnownRotations()
{
    const Eigen::Matrix3d a = Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
    const Eigen::Matrix3d turn = Eigen::AngleAxisd(0.7, Eigen::Vector3d(0, 1, 0)).toRotationMatrix();
    QVERIFY(std::abs(geodesicAngle(a, a)) < 1e-6);
    QVERIFY(std::abs(geodesicAngle(a, a * turn) - 0.7) < 1e-9);
    QVERIFY(std::abs(geodesicAngle(a, turn * a) - 0.7) < 1e-9);
    const Eigen::Matrix3d half = Eigen::AngleAxisd(M_PI, Eigen::Vector3d(1, 0, 0)).toRotationMatrix();
    QVERIFY(std::abs(geodesicAngle(Eigen::Matrix3d::Identity(), half) - M_PI) < 1e-6);
}

void TestMetrics::diversityOfIdenticalSamplesIsZero()
{
    Eigen::MatrixXf same(30, 8);
    same.rowwise() = Eigen::RowVectorXf::LinSpaced(8, -1, 1);
    std::mt19937_64 rng(1);
    QCOMPARE(diversity(same, 10, rng), 0.0);
}

void TestMetrics::diversityNeverPairsASampleWithItself()
{
    // Two samples 5 apart: every pair of distinct samples is 5 apart, whatever is drawn.
    Eigen::MatrixXf two(2, 2);
    two << 0, 0, 3, 4;
    std::mt19937_64 rng(5);
    QVERIFY(std::abs(diversity(two, 10, rng) - 5.0) < 1e-6);
    // Three points on a line at 0, 3 and 4: the pairs are 3, 4 and 1 apart, equally likely: 8 / 3.
    Eigen::MatrixXf three(3, 1);
    three << 0, 3, 4;
    const double d = diversity(three, 200000, rng);
    QVERIFY2(std::abs(d - 8.0 / 3.0) < 0.02, std::to_string(d).c_str());
}

void TestMetrics::accuracyCountsHits()
{
    QCOMPARE(accuracy({ 1, 2, 3, 4 }, { 1, 0, 3, 0 }), 0.5);
    QCOMPARE(accuracy({}, {}), 0.0);
}

QTEST_APPLESS_MAIN(TestMetrics)
#include "tst_metrics.moc"
