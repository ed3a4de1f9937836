// model/tsne.h: well-separated Gaussian clusters stay apart (exact and Barnes-Hut), the KL divergence
// falls, a seed gives one result, cancellation stops early, and trustworthiness on cases worked out
// by hand.

#include "model/tsne.h"

#include <QTest>

#include <random>

using namespace ms::model;
using ms::Result;

namespace {

// `clusters` Gaussian blobs of unit variance in `dims` dimensions, centres drawn with a spread of 10
// per coordinate (about 100 standard deviations apart in 50-D): point i belongs to cluster i % clusters.
Eigen::MatrixXf blobs(int n, int dims, int clusters, unsigned seed)
{
    std::mt19937 rng(seed);
    std::normal_distribution<float> normal;
    Eigen::MatrixXf centres(clusters, dims);
    for (int c = 0; c < clusters; ++c)
        for (int j = 0; j < dims; ++j)
            centres(c, j) = 10 * normal(rng);
    Eigen::MatrixXf x(n, dims);
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < dims; ++j)
            x(i, j) = centres(i % clusters, j) + normal(rng);
    return x;
}

// The share of points whose k nearest embedded neighbours are all of their own cluster.
double pureNeighbourhoods(const Eigen::MatrixX2d& y, int clusters, int k)
{
    const int n = int(y.rows());
    int pure = 0;
    for (int i = 0; i < n; ++i) {
        std::vector<std::pair<double, int>> d;
        for (int j = 0; j < n; ++j)
            if (j != i)
                d.push_back({ (y.row(i) - y.row(j)).squaredNorm(), j });
        std::partial_sort(d.begin(), d.begin() + k, d.end());
        bool ok = true;
        for (int m = 0; m < k; ++m)
            ok = ok && d[std::size_t(m)].second % clusters == i % clusters;
        pure += ok;
    }
    return double(pure) / n;
}

} // namespace

class TestTsne : public QObject
{
    Q_OBJECT
private slots:
    void clustersStayApart_data();
    void clustersStayApart();
    void sameSeedSameResult();
    void cancellationStopsEarly();
    void trustworthinessByHand();
    void badInput();
    void newPointsJoinTheirNeighbours();
};

void TestTsne::clustersStayApart_data()
{
    QTest::addColumn<int>("method");
    QTest::addRow("exact") << int(TsneOptions::Method::Exact);
    QTest::addRow("barnes-hut") << int(TsneOptions::Method::BarnesHut);
}

void TestTsne::clustersStayApart()
{
    QFETCH(int, method);
    const Eigen::MatrixXf x = blobs(200, 50, 4, 11);
    TsneOptions o;
    o.method = TsneOptions::Method(method);
    o.threads = 2;
    std::vector<std::pair<int, double>> kl;
    o.progress = [&](int it, int total, double value) {
        kl.push_back({ it, value });
        return it <= total;
    };
    const Result<TsneResult> r = tsne(x, o);
    QVERIFY2(r, r ? "" : r.error().message.c_str());
    QCOMPARE(r->exact, method == int(TsneOptions::Method::Exact));
    QCOMPARE(r->iterations, 1000);
    QVERIFY(!r->cancelled);
    QCOMPARE(r->points.rows(), 200);
    QVERIFY(r->points.allFinite());
    // Every point's 10 nearest neighbours on the map are of its own cluster.
    QCOMPARE(pureNeighbourhoods(r->points, 4, 10), 1.0);
    // Progress every 50 iterations: 20 reports; the KL after the early exaggeration (300) is above
    // the final one, and the final report matches the result.
    QCOMPARE(int(kl.size()), 20);
    QCOMPARE(kl[5].first, 300);
    QVERIFY2(kl[5].second > kl.back().second, qPrintable(QString("%1 %2").arg(kl[5].second).arg(kl.back().second)));
    QVERIFY(std::abs(kl.back().second - r->kl) < 1e-9);
    QVERIFY(r->kl > 0 && r->kl < 2);
    const Result<double> t = trustworthiness(x, r->points, 12);
    QVERIFY(t);
    QVERIFY2(*t > 0.9, qPrintable(QString::number(*t)));
}

void TestTsne::sameSeedSameResult()
{
    const Eigen::MatrixXf x = blobs(300, 20, 3, 5);
    TsneOptions o;
    o.method = TsneOptions::Method::BarnesHut;
    o.init = TsneOptions::Init::Random;
    o.iterations = 300;
    o.seed = 7;
    o.threads = 1;
    const Result<TsneResult> a = tsne(x, o);
    o.threads = 2; // the thread count does not change the result
    const Result<TsneResult> b = tsne(x, o);
    o.seed = 8;
    const Result<TsneResult> c = tsne(x, o);
    QVERIFY(a && b && c);
    QVERIFY(a->points == b->points);
    QCOMPARE(a->kl, b->kl);
    QVERIFY((a->points - c->points).cwiseAbs().maxCoeff() > 1e-3);
    // PCA initialisation does not depend on the seed at all.
    o.init = TsneOptions::Init::Pca;
    o.method = TsneOptions::Method::Exact;
    const Result<TsneResult> d = tsne(x, o);
    o.seed = 1;
    const Result<TsneResult> e = tsne(x, o);
    QVERIFY(d && e);
    QVERIFY(d->points == e->points);
}

void TestTsne::cancellationStopsEarly()
{
    const Eigen::MatrixXf x = blobs(200, 10, 2, 3);
    for (auto method : { TsneOptions::Method::Exact, TsneOptions::Method::BarnesHut }) {
        TsneOptions o;
        o.method = method;
        o.progressEvery = 10;
        int calls = 0;
        o.progress = [&](int it, int total, double) {
            ++calls;
            return !(it >= 100 && total == 1000);
        };
        const Result<TsneResult> r = tsne(x, o);
        QVERIFY(r);
        QVERIFY(r->cancelled);
        QCOMPARE(r->iterations, 100);
        QCOMPARE(calls, 10);
        QVERIFY(r->points.allFinite());
    }
}

void TestTsne::trustworthinessByHand()
{
    // A perfect embedding: 2-D data embedded as itself.
    const Eigen::MatrixXf plane = blobs(60, 2, 3, 9);
    const Result<double> one = trustworthiness(plane, plane.cast<double>(), 5);
    QVERIFY(one);
    QCOMPARE(*one, 1.0);
    // Five points on a line at 0, 1, 3, 7, 12; the embedding swaps the second and third (0, 3, 1, 7,
    // 12). With k = 1 the intruders and their data ranks are: point 0's nearest (2) has rank 2,
    // point 1's (2) rank 2, point 2's (0) rank 2, point 3's (1) rank 3, point 4's (3) rank 1, so the
    // sum of (rank - k) is 1 + 1 + 1 + 2 = 5 and T = 1 - 2 / (5 * 1 * (10 - 3 - 1)) * 5 = 2/3.
    Eigen::MatrixXf line = Eigen::MatrixXf::Zero(5, 3);
    line.col(0) << 0, 1, 3, 7, 12;
    Eigen::MatrixXd moved = Eigen::MatrixXd::Zero(5, 2);
    moved.col(1) << 0, 3, 1, 7, 12;
    const Result<double> t = trustworthiness(line, moved, 1);
    QVERIFY(t);
    QVERIFY2(std::abs(*t - 2.0 / 3.0) < 1e-12, qPrintable(QString::number(*t, 'g', 17)));
    QVERIFY(!trustworthiness(line, moved, 3)); // k must be below N / 2
    QVERIFY(!trustworthiness(line, moved.topRows(4), 1));
}

void TestTsne::badInput()
{
    QVERIFY(!tsne(Eigen::MatrixXf::Zero(1, 4)));
    TsneOptions o;
    o.perplexity = 10;
    const Result<TsneResult> few = tsne(blobs(10, 4, 2, 1), o);
    QVERIFY(!few);
    QVERIFY2(few.error().message.find("perplexity") != std::string::npos, few.error().message.c_str());
    Eigen::MatrixXf nan = blobs(20, 4, 2, 1);
    nan(3, 2) = std::numeric_limits<float>::quiet_NaN();
    o.perplexity = 5;
    QVERIFY(!tsne(nan, o));
    // The exact method's N^2 matrices are refused past kMaxExactPoints, before anything is allocated.
    TsneOptions exact;
    exact.method = TsneOptions::Method::Exact;
    const Result<TsneResult> big = tsne(Eigen::MatrixXf::Random(kMaxExactPoints + 1, 2), exact);
    QVERIFY(!big);
    QVERIFY2(big.error().message.find("Barnes-Hut") != std::string::npos, big.error().message.c_str());
    // Coinciding points (a library with duplicate clips) give finite maps with both methods.
    Eigen::MatrixXf same = blobs(120, 4, 2, 1);
    same.bottomRows(60) = same.topRows(60);
    for (auto method : { TsneOptions::Method::Exact, TsneOptions::Method::BarnesHut }) {
        o.method = method;
        o.iterations = 200;
        const Result<TsneResult> r = tsne(same, o);
        QVERIFY(r);
        QVERIFY(r->points.allFinite());
        QVERIFY(std::isfinite(r->kl));
    }
}

// placeOnEmbedding by hand: 1-D points at 0, 10 and 1000, embedded at (0, 0), (1, 0) and (5, 5). A new
// point at 0 with perplexity 1 (entropy 0: all weight on the nearest) lands on (0, 0); one at 5, as
// far from 0 as from 10, with perplexity 2 (two equal weights; 1000 is e^-(995^2 - 25^2) beta away)
// lands halfway, on (0.5, 0). The embedding itself does not move.
void TestTsne::newPointsJoinTheirNeighbours()
{
    Eigen::MatrixXf data(3, 1);
    data << 0, 10, 1000;
    Eigen::MatrixX2d embedded(3, 2);
    embedded << 0, 0, 1, 0, 5, 5;
    Eigen::MatrixXf added(1, 1);
    added << 0;
    ms::Result<Eigen::MatrixX2d> one = ms::model::placeOnEmbedding(data, embedded, added, 1.0);
    QVERIFY(one);
    QVERIFY2((one->row(0) - Eigen::RowVector2d(0, 0)).norm() < 1e-3, qPrintable(QString::number(one->norm())));
    added << 5;
    ms::Result<Eigen::MatrixX2d> half = ms::model::placeOnEmbedding(data, embedded, added, 2.0);
    QVERIFY(half);
    QVERIFY2((half->row(0) - Eigen::RowVector2d(0.5, 0)).norm() < 1e-3,
        qPrintable(QString("%1 %2").arg((*half)(0, 0)).arg((*half)(0, 1))));
    // Nothing to place, and bad input.
    QVERIFY(ms::model::placeOnEmbedding(data, embedded, Eigen::MatrixXf(0, 1), 2.0)->rows() == 0);
    QVERIFY(!ms::model::placeOnEmbedding(data, embedded, Eigen::MatrixXf::Zero(1, 2), 2.0));
    QVERIFY(!ms::model::placeOnEmbedding(data, embedded.topRows(2), added, 2.0));
    QVERIFY(!ms::model::placeOnEmbedding(data, embedded, added, 4.0));
}

QTEST_GUILESS_MAIN(TestTsne)
#include "tst_tsne.moc"
