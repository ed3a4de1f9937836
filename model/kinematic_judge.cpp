// The kinematic judge: see model/kinematic_judge.h.

#include "model/kinematic_judge.h"

#include "model/metrics.h"

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <deque>

namespace ms::model {

namespace {

// The value below which a share p of `v` lies, linearly interpolated between order statistics.
double percentile(std::vector<double> v, double p)
{
    std::sort(v.begin(), v.end());
    const double at = p * double(v.size() - 1);
    const std::size_t lo = std::size_t(std::floor(at));
    const std::size_t hi = std::min(lo + 1, v.size() - 1);
    return v[lo] + (at - double(lo)) * (v[hi] - v[lo]);
}

double mean(const std::vector<double>& v)
{
    double s = 0;
    for (double x : v)
        s += x;
    return s / double(v.size());
}

double stddev(const std::vector<double>& v)
{
    const double m = mean(v);
    double s = 0;
    for (double x : v)
        s += (x - m) * (x - m);
    return std::sqrt(s / double(v.size()));
}

// Row-wise softmax of logits, in place.
void softmaxRows(Eigen::MatrixXd& z)
{
    for (Eigen::Index i = 0; i < z.rows(); ++i) {
        const double top = z.row(i).maxCoeff();
        z.row(i) = (z.row(i).array() - top).exp().matrix();
        z.row(i) /= z.row(i).sum();
    }
}

} // namespace

Eigen::VectorXd kinematicFeatures(const float* rows, int rowCount)
{
    using L = FeatureLayout;
    static const ModelSkeleton skeleton = bandaiSkeleton();
    const int T = rowCount;
    const std::size_t n = std::size_t(rowCount);
    std::vector<double> height(n), speed(n), angle(n), side(n), forward(n);
    Eigen::VectorXd out(kKinematicFeatureDim);
    int k = 0;
    std::vector<Eigen::Matrix3d> global(std::size_t(T) * kJoints);
    for (int t = 0; t < T; ++t)
        for (int j = 0; j < kJoints; ++j)
            global[std::size_t(t) * kJoints + std::size_t(j)]
                = matrixFrom6d(rows + std::size_t(t) * kFeatureDim + L::rot + 6 * j);
    for (int j = 0; j < kJoints; ++j) {
        const int parent = skeleton.parents[std::size_t(j)];
        for (int t = 0; t < T; ++t) {
            const float* row = rows + std::size_t(t) * kFeatureDim;
            const float* ric = row + L::ric + 3 * j;
            const float* vel = row + L::vel + 3 * j;
            side[std::size_t(t)] = ric[0];
            height[std::size_t(t)] = ric[1];
            forward[std::size_t(t)] = ric[2];
            speed[std::size_t(t)]
                = std::sqrt(double(vel[0]) * vel[0] + double(vel[1]) * vel[1] + double(vel[2]) * vel[2]) * kModelFps;
            const Eigen::Matrix3d& g = global[std::size_t(t) * kJoints + std::size_t(j)];
            const Eigen::Matrix3d local
                = parent < 0 ? g : global[std::size_t(t) * kJoints + std::size_t(parent)].transpose() * g;
            angle[std::size_t(t)] = geodesicAngle(Eigen::Matrix3d::Identity(), local);
        }
        for (double v : { mean(height), stddev(height), percentile(height, 0.1), percentile(height, 0.9) })
            out[k++] = v;
        for (double v : { mean(speed), stddev(speed), percentile(speed, 0.9) })
            out[k++] = v;
        for (double v : { mean(angle), stddev(angle), percentile(angle, 0.1), percentile(angle, 0.9) })
            out[k++] = v;
        for (double v : { mean(side), stddev(side), mean(forward), stddev(forward) })
            out[k++] = v;
    }
    std::vector<double> rootSpeed(n), turn(n);
    for (int t = 0; t < T; ++t) {
        const float* row = rows + std::size_t(t) * kFeatureDim;
        rootSpeed[std::size_t(t)] = std::hypot(double(row[L::vel2]), double(row[L::vel2 + 1])) * kModelFps;
        turn[std::size_t(t)] = std::abs(double(row[L::omega])) * kModelFps;
    }
    for (double v : { mean(rootSpeed), stddev(rootSpeed), percentile(rootSpeed, 0.1), percentile(rootSpeed, 0.9),
             mean(turn), stddev(turn) })
        out[k++] = v;
    return out;
}

Result<SoftmaxRegression> SoftmaxRegression::fit(
    const Eigen::MatrixXd& x, const std::vector<int>& y, int classes, const SoftmaxRegressionOptions& o)
{
    const Eigen::Index N = x.rows(), D = x.cols(), K = classes;
    if (N == 0 || std::size_t(N) != y.size() || classes < 2)
        return makeError(Error::Kind::Usage, "logistic regression needs samples, one label each, and two classes");
    std::vector<int> perClass(std::size_t(K), 0);
    for (int c : y) {
        if (c < 0 || c >= classes)
            return makeError(Error::Kind::Usage, "logistic regression: label " + std::to_string(c) + " out of range");
        ++perClass[std::size_t(c)];
    }
    for (int c = 0; c < classes; ++c)
        if (!perClass[std::size_t(c)])
            return makeError(Error::Kind::Usage, "logistic regression: class " + std::to_string(c) + " has no sample");

    SoftmaxRegression m;
    m.m_mean = x.colwise().mean().transpose();
    m.m_scale = ((x.rowwise() - m.m_mean.transpose()).array().square().colwise().mean().sqrt()).transpose();
    for (Eigen::Index d = 0; d < D; ++d)
        m.m_scale[d] = m.m_scale[d] > 1e-9 ? 1.0 / m.m_scale[d] : 0.0; // a constant feature is ignored
    const Eigen::MatrixXd xs = (x.rowwise() - m.m_mean.transpose()) * m.m_scale.asDiagonal();
    Eigen::MatrixXd onehot = Eigen::MatrixXd::Zero(N, K);
    for (Eigen::Index i = 0; i < N; ++i)
        onehot(i, y[std::size_t(i)]) = 1;

    // theta = [W row-major (K x D), b (K)]; loss and gradient.
    const Eigen::Index P = K * D + K;
    auto evaluate = [&](const Eigen::VectorXd& theta, Eigen::VectorXd& grad) {
        const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> w(
            theta.data(), K, D);
        const Eigen::Map<const Eigen::VectorXd> b(theta.data() + K * D, K);
        Eigen::MatrixXd z = xs * w.transpose();
        z.rowwise() += b.transpose();
        double loss = 0;
        for (Eigen::Index i = 0; i < N; ++i) {
            const double top = z.row(i).maxCoeff();
            const double lse = top + std::log((z.row(i).array() - top).exp().sum());
            loss += lse - z(i, y[std::size_t(i)]);
        }
        loss /= double(N);
        softmaxRows(z);
        const Eigen::MatrixXd diff = (z - onehot) / double(N);
        grad.resize(P);
        Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> gw(grad.data(), K, D);
        gw = diff.transpose() * xs + o.l2 * w;
        grad.tail(K) = diff.colwise().sum().transpose();
        return loss + 0.5 * o.l2 * w.squaredNorm();
    };

    // L-BFGS (10 pairs) with a backtracking Armijo line search, from zero.
    constexpr int kPairs = 10;
    Eigen::VectorXd theta = Eigen::VectorXd::Zero(P), grad;
    double loss = evaluate(theta, grad);
    std::deque<Eigen::VectorXd> sHist, yHist;
    std::deque<double> rhoHist;
    int it = 0;
    for (; it < o.maxIterations && grad.cwiseAbs().maxCoeff() > o.gradientTolerance; ++it) {
        Eigen::VectorXd q = grad;
        std::vector<double> alpha(sHist.size());
        for (std::size_t h = sHist.size(); h-- > 0;) {
            alpha[h] = rhoHist[h] * sHist[h].dot(q);
            q -= alpha[h] * yHist[h];
        }
        if (!sHist.empty())
            q *= sHist.back().dot(yHist.back()) / yHist.back().squaredNorm();
        else
            q /= std::max(1.0, grad.norm());
        for (std::size_t h = 0; h < sHist.size(); ++h) {
            const double beta = rhoHist[h] * yHist[h].dot(q);
            q += sHist[h] * (alpha[h] - beta);
        }
        Eigen::VectorXd direction = -q;
        double slope = grad.dot(direction);
        if (slope >= 0) { // not a descent direction: restart from the gradient
            sHist.clear();
            yHist.clear();
            rhoHist.clear();
            direction = -grad / std::max(1.0, grad.norm());
            slope = grad.dot(direction);
        }
        double step = 1;
        Eigen::VectorXd next, nextGrad;
        double nextLoss = 0;
        for (int tries = 0; tries < 40; ++tries, step *= 0.5) {
            next = theta + step * direction;
            nextLoss = evaluate(next, nextGrad);
            if (nextLoss <= loss + 1e-4 * step * slope)
                break;
        }
        if (!(nextLoss < loss))
            break; // no progress in double precision: converged
        const Eigen::VectorXd s = next - theta, yv = nextGrad - grad;
        const double sy = s.dot(yv);
        if (sy > 1e-12) {
            sHist.push_back(s);
            yHist.push_back(yv);
            rhoHist.push_back(1.0 / sy);
            if (int(sHist.size()) > kPairs) {
                sHist.pop_front();
                yHist.pop_front();
                rhoHist.pop_front();
            }
        }
        theta = std::move(next);
        grad = std::move(nextGrad);
        loss = nextLoss;
    }
    m.m_weights
        = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(theta.data(), K, D);
    m.m_bias = theta.tail(K);
    m.m_iterations = it;
    return m;
}

Eigen::VectorXd SoftmaxRegression::probabilities(const Eigen::VectorXd& x) const
{
    const Eigen::VectorXd xs = (x - m_mean).cwiseProduct(m_scale);
    Eigen::MatrixXd z = (m_weights * xs + m_bias).transpose();
    softmaxRows(z);
    return z.row(0).transpose();
}

int SoftmaxRegression::predict(const Eigen::VectorXd& x) const
{
    Eigen::Index best = 0;
    ((m_weights * (x - m_mean).cwiseProduct(m_scale)) + m_bias).maxCoeff(&best);
    return int(best);
}

namespace {

// The windows of one clip: `window` rows every `stride` rows, or the whole clip when shorter.
template <typename Fn> void forEachWindow(int rows, int window, int stride, Fn fn)
{
    if (rows <= window) {
        fn(0, rows);
        return;
    }
    for (int first = 0; first + window <= rows; first += stride)
        fn(first, window);
}

} // namespace

Result<KinematicJudge> KinematicJudge::train(ClassifierTarget target, const std::vector<std::string>& labels,
    const std::vector<const FeatureClip*>& trainClips, const std::vector<const FeatureClip*>& testClips,
    const KinematicJudgeOptions& o)
{
    const auto start = std::chrono::steady_clock::now();
    if (o.window < 1 || o.stride < 1)
        return makeError(Error::Kind::Usage, "the kinematic judge needs a positive window and stride");
    KinematicJudge judge;
    judge.m_target = target;
    judge.m_labels = labels;

    // Features and labels of every window of the clips (and of their mirrors).
    auto gather = [&](const std::vector<const FeatureClip*>& clips, std::vector<Eigen::VectorXd>& features,
                      std::vector<int>& y) -> Status {
        for (const FeatureClip* clip : clips) {
            const std::string& name = classifierLabel(*clip->entry, target);
            const int label = judge.labelIndex(name);
            if (label < 0)
                return makeError(Error::Kind::Usage,
                    clip->entry->file.string() + ": " + toString(target) + " label '" + name
                        + "' is not one of the judge's labels");
            // A FeatureClip::mirrored copy carries its source's label: swap it as the trainer does.
            const int own = clip->mirrored ? judge.labelIndex(mirroredLabel(name, labels)) : label;
            std::vector<float> mirrored;
            for (bool mirror : { false, true }) {
                if (mirror && !o.mirrors)
                    continue;
                const float* data = clip->data.data();
                int index = own;
                if (mirror) {
                    mirrored = clip->data;
                    mirrorFeatures(mirrored.data(), clip->rows);
                    data = mirrored.data();
                    index = judge.labelIndex(mirroredLabel(labels[std::size_t(own)], labels));
                }
                forEachWindow(clip->rows, o.window, o.stride, [&](int first, int count) {
                    features.push_back(kinematicFeatures(data + std::size_t(first) * kFeatureDim, count));
                    y.push_back(index);
                });
            }
        }
        return Ok {};
    };
    std::vector<Eigen::VectorXd> trainFeatures, testFeatures;
    std::vector<int> trainY, testY;
    if (Status st = gather(trainClips, trainFeatures, trainY); !st)
        return st.error();
    if (Status st = gather(testClips, testFeatures, testY); !st)
        return st.error();
    Eigen::MatrixXd x(Eigen::Index(trainFeatures.size()), kKinematicFeatureDim);
    for (std::size_t i = 0; i < trainFeatures.size(); ++i)
        x.row(Eigen::Index(i)) = trainFeatures[i].transpose();
    Result<SoftmaxRegression> model = SoftmaxRegression::fit(x, trainY, int(labels.size()), o.regression);
    if (!model)
        return makeError(
            model.error().kind, std::string(toString(target)) + " kinematic judge: " + model.error().message);
    judge.m_model = std::move(*model);

    auto accuracyOn = [&](const std::vector<Eigen::VectorXd>& features, const std::vector<int>& y) {
        int correct = 0;
        for (std::size_t i = 0; i < features.size(); ++i)
            correct += judge.m_model.predict(features[i]) == y[i];
        return features.empty() ? 0.0 : double(correct) / double(features.size());
    };
    judge.m_report.trainWindows = int(trainFeatures.size());
    judge.m_report.testWindows = int(testFeatures.size());
    judge.m_report.trainAccuracy = accuracyOn(trainFeatures, trainY);
    judge.m_report.testAccuracy = accuracyOn(testFeatures, testY);
    judge.m_report.iterations = judge.m_model.iterations();
    judge.m_report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return judge;
}

int KinematicJudge::labelIndex(const std::string& name) const
{
    const auto it = std::find(m_labels.begin(), m_labels.end(), name);
    return it == m_labels.end() ? -1 : int(it - m_labels.begin());
}

int KinematicJudge::classify(const float* rows, int rowCount) const
{
    return m_model.predict(kinematicFeatures(rows, rowCount));
}

} // namespace ms::model
