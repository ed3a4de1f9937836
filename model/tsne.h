#pragma once
// t-SNE (van der Maaten and Hinton 2008) for the style map: N points in D dimensions onto the plane.
// No torch here, Eigen only.
//
// Input similarities: Gaussian conditionals calibrated to a perplexity by binary search, symmetrised
// and normalised. Small sets use every pair and the exact gradient (O(N^2) per iteration); larger ones
// (van der Maaten 2014) use the 3 * perplexity nearest neighbours of each point and a Barnes-Hut
// quadtree for the repulsive forces (O(N log N)). The optimiser is the reference one: early
// exaggeration, momentum 0.5 then 0.8, per-coordinate gains (+0.2 / x0.8, at least 0.01).

#include "io/error.h"

#include <Eigen/Core>

#include <functional>
#include <vector>

namespace ms::model {

// The largest set the exact method takes (its memory grows as N^2).
inline constexpr int kMaxExactPoints = 8000;

struct TsneOptions {
    double perplexity = 30;
    int iterations = 1000;
    int exaggerationIterations = 250; // with momentum 0.5; momentum 0.8 afterwards
    double exaggeration = 12;
    double learningRate = 0; // 0: max(N / exaggeration / 4, 50), scikit-learn's "auto"
    enum class Method { Auto, Exact, BarnesHut };
    Method method = Method::Auto; // Auto: exact up to exactMaxPoints
    int exactMaxPoints = 1000;
    double theta = 0.5; // Barnes-Hut: a cell of width w at distance d is one body when w / d < theta
    enum class Init { Pca, Random };
    Init init = Init::Pca; // PCA: the first two principal components scaled to a std of 1e-4
    unsigned long long seed = 0; // Random init (and nothing else: the rest is deterministic)
    int threads = 1; // the result does not depend on it
    // Called every progressEvery iterations and after the last with (iteration, iterations, KL
    // divergence of that iteration, exaggeration removed); returning false stops the optimisation.
    std::function<bool(int, int, double)> progress;
    int progressEvery = 50;
};

struct TsneResult {
    Eigen::MatrixX2d points; // N x 2
    double kl = 0; // KL(P || Q) of the final embedding (Barnes-Hut: Q's normaliser approximated)
    int iterations = 0; // done; fewer than asked when cancelled
    bool cancelled = false;
    bool exact = false;
    double affinitySeconds = 0; // neighbours (or all distances) and the perplexity calibration
    double optimiseSeconds = 0;
};

// Rows of `data` are the points. Errors: fewer than 2 points, a perplexity that is not below N, a
// non-finite value, bad options, the exact method on more than kMaxExactPoints points, no memory.
Result<TsneResult> tsne(const Eigen::MatrixXf& data, const TsneOptions& options = {});

// New points on an existing embedding, which stays as it is (t-SNE has no mapping for points it was
// not fitted on): each row of `added` gets Gaussian conditionals over its min(N, 3 * perplexity + 1)
// nearest rows of `data`, calibrated to `perplexity` as the fitted points' were, and lies at the
// mean of those rows' embedded points weighted by them. So a new point lies among the points it is
// most similar to, inside their convex hull. Errors: mismatched sizes, non-finite values, a
// perplexity not in (0, N].
Result<Eigen::MatrixX2d> placeOnEmbedding(
    const Eigen::MatrixXf& data, const Eigen::MatrixX2d& embedded, const Eigen::MatrixXf& added, double perplexity);

// Trustworthiness T(k) (Venna and Kaski 2001) of `embedded` (rows: the same points as `data`):
// 1 - 2 / (N k (2N - 3k - 1)) * sum over points i of sum over the embedded k nearest neighbours j of
// i that are not among its k nearest in `data` of (rank of j among i's neighbours in data - k).
// 1 when every embedded neighbourhood is a data neighbourhood. Needs 1 <= k < N / 2. O(N^2 log N).
Result<double> trustworthiness(const Eigen::MatrixXf& data, const Eigen::MatrixXd& embedded, int k);

} // namespace ms::model
