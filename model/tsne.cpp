// t-SNE: perplexity calibration, exact and Barnes-Hut gradients, the reference optimiser.

#include "model/tsne.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <string>
#include <thread>

namespace ms::model {

namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t)
{
    return std::chrono::duration<double>(Clock::now() - t).count();
}

// f(begin, end) over [0, n) in `threads` contiguous chunks. Each index is handled by exactly one
// call, so per-index results do not depend on the thread count.
template <class F> void parallelFor(int n, int threads, const F& f, int minPerThread = 64)
{
    threads = std::max(1, std::min(threads, n / minPerThread));
    if (threads <= 1) {
        f(0, n);
        return;
    }
    std::vector<std::thread> pool;
    const int chunk = (n + threads - 1) / threads;
    for (int t = 1; t < threads; ++t)
        pool.emplace_back([&, t] { f(std::min(n, t * chunk), std::min(n, (t + 1) * chunk)); });
    f(0, std::min(n, chunk));
    for (std::thread& th : pool)
        th.join();
}

// Gaussian conditionals p_j|i over `n` squared distances, calibrated so that their entropy is
// log(perplexity) (binary search on the precision beta, as in the reference implementation).
void calibrateRow(const double* d2, int n, double perplexity, double* p)
{
    const double target = std::log(perplexity);
    const double dmin = *std::min_element(d2, d2 + n); // shift: the nearest point never underflows
    double beta = 1, lo = -1, hi = -1; // -1: no bound yet
    for (int step = 0; step < 200; ++step) {
        double sum = 0, weighted = 0;
        for (int j = 0; j < n; ++j) {
            p[j] = std::exp(-beta * (d2[j] - dmin));
            sum += p[j];
            weighted += p[j] * (d2[j] - dmin);
        }
        const double entropy = std::log(sum) + beta * weighted / sum;
        const double diff = entropy - target;
        if (std::abs(diff) < 1e-5)
            break;
        if (diff > 0) { // too flat: sharpen
            lo = beta;
            beta = hi < 0 ? beta * 2 : (beta + hi) / 2;
        } else {
            hi = beta;
            beta = lo < 0 ? beta / 2 : (beta + lo) / 2;
        }
    }
    double sum = 0;
    for (int j = 0; j < n; ++j)
        sum += p[j];
    for (int j = 0; j < n; ++j)
        p[j] /= sum;
}

// Squared Euclidean distances of rows [begin, end) to every row (the Gram trick, in double).
Eigen::MatrixXd squaredDistances(const Eigen::MatrixXd& x, const Eigen::VectorXd& norms, int begin, int end)
{
    Eigen::MatrixXd d = -2.0 * (x.middleRows(begin, end - begin) * x.transpose());
    d.colwise() += norms.segment(begin, end - begin);
    d.rowwise() += norms.transpose();
    return d.cwiseMax(0.0);
}

// Symmetric sparse P (CSR), normalised to sum 1.
struct SparseP {
    std::vector<int> start, col;
    std::vector<double> val;
};

SparseP sparseAffinities(const Eigen::MatrixXd& x, double perplexity, int threads)
{
    const int n = int(x.rows());
    const int k = std::min(n - 1, int(3 * perplexity + 1));
    // Candidates from single-precision distances (the GEMM is twice as fast), then the chosen
    // neighbours' distances again in double for the calibration.
    const Eigen::MatrixXf xf = x.cast<float>();
    const Eigen::VectorXf norms = xf.rowwise().squaredNorm();
    std::vector<int> nbr(std::size_t(n) * std::size_t(k));
    std::vector<double> cond(std::size_t(n) * std::size_t(k));
    // Brute-force neighbours in blocks of rows: one GEMM per block keeps memory at block x N.
    constexpr int kBlock = 256;
    const int blocks = (n + kBlock - 1) / kBlock;
    parallelFor(
        blocks, threads,
        [&](int b0, int b1) {
            std::vector<int> order(static_cast<std::size_t>(n));
            std::vector<double> d2(static_cast<std::size_t>(k));
            for (int b = b0; b < b1; ++b) {
                const int r0 = b * kBlock, r1 = std::min(n, r0 + kBlock);
                Eigen::MatrixXf d = -2.0f * (xf.middleRows(r0, r1 - r0) * xf.transpose());
                d.colwise() += norms.segment(r0, r1 - r0);
                d.rowwise() += norms.transpose();
                for (int i = r0; i < r1; ++i) {
                    const auto row = d.row(i - r0);
                    std::iota(order.begin(), order.end(), 0);
                    std::swap(order[std::size_t(i)], order.back()); // self out of the candidates
                    auto closer = [&](int a, int c) { return row(a) < row(c) || (row(a) == row(c) && a < c); };
                    std::nth_element(order.begin(), order.begin() + (k - 1), order.end() - 1, closer);
                    for (int j = 0; j < k; ++j) {
                        const int o = order[std::size_t(j)];
                        nbr[std::size_t(i) * std::size_t(k) + std::size_t(j)] = o;
                        d2[std::size_t(j)] = (x.row(i) - x.row(o)).squaredNorm();
                    }
                    calibrateRow(d2.data(), k, perplexity, &cond[std::size_t(i) * std::size_t(k)]);
                }
            }
        },
        1);
    // P = (P_cond + P_cond^T) / sum: both directions of every pair, merged.
    struct Entry {
        int row, col;
        double val;
    };
    std::vector<Entry> e;
    e.reserve(std::size_t(2) * nbr.size());
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < k; ++j) {
            const std::size_t at = std::size_t(i) * std::size_t(k) + std::size_t(j);
            e.push_back({ i, nbr[at], cond[at] });
            e.push_back({ nbr[at], i, cond[at] });
        }
    std::sort(e.begin(), e.end(),
        [](const Entry& a, const Entry& b) { return a.row < b.row || (a.row == b.row && a.col < b.col); });
    SparseP p;
    p.start.assign(std::size_t(n) + 1, 0);
    double total = 0;
    for (std::size_t a = 0; a < e.size();) {
        std::size_t b = a;
        double v = 0;
        while (b < e.size() && e[b].row == e[a].row && e[b].col == e[a].col)
            v += e[b++].val;
        p.col.push_back(e[a].col);
        p.val.push_back(v);
        ++p.start[std::size_t(e[a].row) + 1];
        total += v;
        a = b;
    }
    for (int i = 0; i < n; ++i)
        p.start[std::size_t(i) + 1] += p.start[std::size_t(i)];
    for (double& v : p.val)
        v /= total;
    return p;
}

Eigen::MatrixXd exactAffinities(const Eigen::MatrixXd& x, double perplexity, int threads)
{
    const int n = int(x.rows());
    const Eigen::VectorXd norms = x.rowwise().squaredNorm();
    const Eigen::MatrixXd d = squaredDistances(x, norms, 0, n);
    Eigen::MatrixXd p = Eigen::MatrixXd::Zero(n, n);
    parallelFor(n, threads, [&](int b, int e) {
        std::vector<double> d2(static_cast<std::size_t>(n - 1)), row(static_cast<std::size_t>(n - 1));
        for (int i = b; i < e; ++i) {
            for (int j = 0, m = 0; j < n; ++j)
                if (j != i)
                    d2[std::size_t(m++)] = d(i, j);
            calibrateRow(d2.data(), n - 1, perplexity, row.data());
            for (int j = 0, m = 0; j < n; ++j)
                if (j != i)
                    p(i, j) = row[std::size_t(m++)];
        }
    });
    Eigen::MatrixXd sym = p + p.transpose();
    sym /= sym.sum();
    return sym;
}

// A quadtree over the embedding for the Barnes-Hut repulsion: square cells, each with its point
// count and centre of mass.
class QuadTree
{
public:
    explicit QuadTree(const Eigen::MatrixX2d& y)
        : m_y(y)
    {
        const Eigen::Vector2d lo = y.colwise().minCoeff(), hi = y.colwise().maxCoeff();
        const Eigen::Vector2d c = (lo + hi) / 2;
        const double half = std::max((hi - lo).maxCoeff() / 2, 1e-12) * (1 + 1e-9);
        m_nodes.reserve(std::size_t(y.rows()) * 4);
        m_nodes.push_back(Node { c.x(), c.y(), half });
        for (int i = 0; i < int(y.rows()); ++i)
            insert(i);
        // What the traversal reads, packed in 32 bytes a cell.
        m_cells.reserve(m_nodes.size());
        for (const Node& nd : m_nodes)
            m_cells.push_back(Cell { nd.count ? nd.mx / nd.count : 0.0, nd.count ? nd.my / nd.count : 0.0,
                4 * nd.half * nd.half, nd.count, nd.child });
        m_nodes.clear();
        m_nodes.shrink_to_fit();
    }

    // The repulsive sum of point i: sum over j != i of q^2 (y_i - y_j) (q = 1 / (1 + d^2)), and sum q.
    void repulsion(int i, double theta2, std::vector<int>& stack, double& fx, double& fy, double& sumQ) const
    {
        const double x = m_y(i, 0), y = m_y(i, 1);
        fx = fy = sumQ = 0;
        stack.clear();
        stack.push_back(0);
        while (!stack.empty()) {
            const Cell& nd = m_cells[std::size_t(stack.back())];
            stack.pop_back();
            const double dx = x - nd.mx, dy = y - nd.my, d2 = dx * dx + dy * dy;
            if (nd.child < 0 || nd.width2 < theta2 * d2) {
                // A leaf holding i holds it at its centre of mass only when its points coincide: then
                // i's own term (q = 1, no force) is taken out.
                double count = nd.count;
                if (nd.child < 0 && d2 == 0)
                    count -= 1;
                if (count <= 0)
                    continue;
                const double q = 1 / (1 + d2);
                sumQ += count * q;
                fx += count * q * q * dx;
                fy += count * q * q * dy;
            } else {
                for (int c = 0; c < 4; ++c)
                    if (m_cells[std::size_t(nd.child + c)].count > 0)
                        stack.push_back(nd.child + c);
            }
        }
    }

private:
    struct Node {
        double cx = 0, cy = 0, half = 0; // the cell
        double mx = 0, my = 0; // sum of positions while building, then their mean
        int count = 0;
        int child = -1; // first of 4 children; -1: a leaf
        int point = -1; // a leaf's first point
    };
    struct Cell {
        double mx, my; // centre of mass
        double width2; // squared cell width
        int count, child;
    };

    static int quadrant(const Node& nd, double x, double y) { return (x >= nd.cx ? 1 : 0) + (y >= nd.cy ? 2 : 0); }

    void insert(int i)
    {
        const double x = m_y(i, 0), y = m_y(i, 1);
        int n = 0;
        for (int depth = 0;; ++depth) {
            if (m_nodes[std::size_t(n)].child < 0) {
                Node& leaf = m_nodes[std::size_t(n)];
                if (leaf.count == 0) {
                    leaf.point = i;
                    leaf.count = 1;
                    leaf.mx = x;
                    leaf.my = y;
                    return;
                }
                const double px = m_y(leaf.point, 0), py = m_y(leaf.point, 1);
                // Coinciding points (or cells too small to split further) share one leaf.
                if ((px == x && py == y) || depth >= 40) {
                    ++leaf.count;
                    leaf.mx += x;
                    leaf.my += y;
                    return;
                }
                split(n);
            }
            Node& nd = m_nodes[std::size_t(n)];
            ++nd.count;
            nd.mx += x;
            nd.my += y;
            n = nd.child + quadrant(nd, x, y);
        }
    }

    // Turns leaf n (all of whose points coincide) into a cell with four children.
    void split(int n)
    {
        const Node old = m_nodes[std::size_t(n)];
        const int first = int(m_nodes.size());
        const double h = old.half / 2;
        for (int c = 0; c < 4; ++c)
            m_nodes.push_back(Node { old.cx + ((c & 1) ? h : -h), old.cy + ((c & 2) ? h : -h), h });
        Node& moved = m_nodes[std::size_t(first + quadrant(old, m_y(old.point, 0), m_y(old.point, 1)))];
        moved.count = old.count;
        moved.mx = old.mx;
        moved.my = old.my;
        moved.point = old.point;
        Node& nd = m_nodes[std::size_t(n)];
        nd.child = first;
        nd.point = -1;
    }

    const Eigen::MatrixX2d& m_y;
    std::vector<Node> m_nodes; // while building
    std::vector<Cell> m_cells;
};

// KL(P || Q) over the pairs with p > 0, Q = w / z with w = 1 / (1 + d^2).
double klSparse(const SparseP& p, const Eigen::MatrixX2d& y, double z)
{
    double kl = 0;
    const int n = int(y.rows());
    for (int i = 0; i < n; ++i)
        for (int a = p.start[std::size_t(i)]; a < p.start[std::size_t(i) + 1]; ++a) {
            const int j = p.col[std::size_t(a)];
            const double pij = p.val[std::size_t(a)];
            const double q = 1 / (1 + (y.row(i) - y.row(j)).squaredNorm()) / z;
            kl += pij * std::log(std::max(pij, 1e-12) / std::max(q, 1e-12));
        }
    return kl;
}

Eigen::MatrixX2d initialPoints(const Eigen::MatrixXd& x, const TsneOptions& o)
{
    const int n = int(x.rows());
    Eigen::MatrixX2d y(n, 2);
    if (o.init == TsneOptions::Init::Random || x.cols() < 2) {
        std::mt19937_64 rng(o.seed);
        std::normal_distribution<double> normal(0.0, 1e-4);
        for (int i = 0; i < n; ++i)
            for (int c = 0; c < 2; ++c)
                y(i, c) = normal(rng);
        return y;
    }
    const Eigen::MatrixXd centred = x.rowwise() - x.colwise().mean();
    const Eigen::MatrixXd cov = centred.transpose() * centred;
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(cov);
    const int d = int(x.cols());
    for (int c = 0; c < 2; ++c) {
        Eigen::VectorXd v = eig.eigenvectors().col(d - 1 - c); // ascending eigenvalues
        Eigen::Index big = 0;
        v.cwiseAbs().maxCoeff(&big);
        if (v(big) < 0) // a fixed sign, so that the result is reproducible
            v = -v;
        y.col(c) = centred * v;
    }
    const double sd = std::sqrt((y.col(0).array() - y.col(0).mean()).square().mean());
    if (sd > 0)
        y *= 1e-4 / sd;
    return y;
}

Result<TsneResult> run(const Eigen::MatrixXf& data, const TsneOptions& o, bool exact);

} // namespace

Result<TsneResult> tsne(const Eigen::MatrixXf& data, const TsneOptions& o)
{
    const int n = int(data.rows());
    if (n < 2)
        return makeError(Error::Kind::Usage, "t-SNE needs at least 2 points; got " + std::to_string(n));
    if (!data.allFinite())
        return makeError(Error::Kind::Usage, "t-SNE input has a NaN or infinite value");
    if (!(o.perplexity > 0) || o.perplexity >= n)
        return makeError(Error::Kind::Usage,
            "the perplexity must be above 0 and below the number of points (" + std::to_string(n) + "); got "
                + std::to_string(o.perplexity));
    if (o.iterations < 1 || o.exaggerationIterations < 0 || !(o.exaggeration >= 1) || !(o.theta >= 0)
        || !(o.learningRate >= 0) || o.progressEvery < 1)
        return makeError(Error::Kind::Usage, "bad t-SNE options");

    const bool exact
        = o.method == TsneOptions::Method::Exact || (o.method == TsneOptions::Method::Auto && n <= o.exactMaxPoints);
    // The exact method holds four N x N matrices of doubles (2 GB at N = 8,000).
    if (exact && n > kMaxExactPoints)
        return makeError(Error::Kind::Usage,
            "exact t-SNE of " + std::to_string(n) + " points would need " + std::to_string((32LL * n * n) >> 20)
                + " MB; use Barnes-Hut (at most " + std::to_string(kMaxExactPoints) + " points exact)");
    try {
        return run(data, o, exact);
    } catch (const std::bad_alloc&) {
        return makeError(Error::Kind::Usage, "not enough memory for t-SNE of " + std::to_string(n) + " points");
    }
}

namespace {

Result<TsneResult> run(const Eigen::MatrixXf& data, const TsneOptions& o, bool exact)
{
    const int n = int(data.rows());
    const Eigen::MatrixXd x = data.cast<double>();
    const int threads = std::max(1, o.threads);
    TsneResult r;
    r.exact = exact;

    auto t = Clock::now();
    Eigen::MatrixXd pDense;
    SparseP pSparse;
    if (exact)
        pDense = exactAffinities(x, o.perplexity, threads);
    else
        pSparse = sparseAffinities(x, o.perplexity, threads);
    r.affinitySeconds = secondsSince(t);
    t = Clock::now();

    Eigen::MatrixX2d y = initialPoints(x, o);
    const double lr = o.learningRate > 0 ? o.learningRate : std::max(n / o.exaggeration / 4, 50.0);
    Eigen::MatrixX2d grad(n, 2), update = Eigen::MatrixX2d::Zero(n, 2), gains = Eigen::MatrixX2d::Ones(n, 2);
    std::vector<double> rowQ(static_cast<std::size_t>(n));
    Eigen::MatrixXd w; // exact: 1 / (1 + d^2) of every pair
    const double theta2 = o.theta * o.theta;

    // The gradient at y with P scaled by `exag`; returns Q's normaliser z.
    auto gradient = [&](double exag) -> double {
        if (exact) {
            w.resize(n, n);
            parallelFor(n, threads, [&](int b, int e) {
                for (int i = b; i < e; ++i)
                    for (int j = 0; j < n; ++j)
                        w(j, i) = i == j ? 0.0 : 1 / (1 + (y.row(i) - y.row(j)).squaredNorm());
            });
            const double z = w.sum();
            parallelFor(n, threads, [&](int b, int e) {
                for (int i = b; i < e; ++i) {
                    double gx = 0, gy = 0;
                    for (int j = 0; j < n; ++j) {
                        const double m = (exag * pDense(j, i) - w(j, i) / z) * w(j, i);
                        gx += m * (y(i, 0) - y(j, 0));
                        gy += m * (y(i, 1) - y(j, 1));
                    }
                    grad(i, 0) = 4 * gx;
                    grad(i, 1) = 4 * gy;
                }
            });
            return z;
        }
        const QuadTree tree(y);
        Eigen::MatrixX2d rep(n, 2);
        parallelFor(n, threads, [&](int b, int e) {
            std::vector<int> stack;
            stack.reserve(256);
            for (int i = b; i < e; ++i) {
                double fx, fy, sq;
                tree.repulsion(i, theta2, stack, fx, fy, sq);
                rep(i, 0) = fx;
                rep(i, 1) = fy;
                rowQ[std::size_t(i)] = sq;
                double ax = 0, ay = 0;
                for (int a = pSparse.start[std::size_t(i)]; a < pSparse.start[std::size_t(i) + 1]; ++a) {
                    const int j = pSparse.col[std::size_t(a)];
                    const double dx = y(i, 0) - y(j, 0), dy = y(i, 1) - y(j, 1);
                    const double m = pSparse.val[std::size_t(a)] / (1 + dx * dx + dy * dy);
                    ax += m * dx;
                    ay += m * dy;
                }
                grad(i, 0) = ax;
                grad(i, 1) = ay;
            }
        });
        double z = 0; // summed in index order: the same for any thread count
        for (double q : rowQ)
            z += q;
        grad = 4 * (exag * grad - rep / z);
        return z;
    };
    auto klOf = [&](double z) -> double {
        if (!exact)
            return klSparse(pSparse, y, z);
        double kl = 0;
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j)
                if (pDense(j, i) > 0 && i != j)
                    kl += pDense(j, i) * std::log(pDense(j, i) / std::max(w(j, i) / z, 1e-300));
        return kl;
    };

    double z = 1;
    for (int it = 0; it < o.iterations; ++it) {
        const bool early = it < o.exaggerationIterations;
        z = gradient(early ? o.exaggeration : 1.0);
        const double momentum = early ? 0.5 : 0.8;
        for (int i = 0; i < n; ++i)
            for (int c = 0; c < 2; ++c) {
                double& g = gains(i, c);
                g = (grad(i, c) > 0) != (update(i, c) > 0) ? g + 0.2 : g * 0.8;
                g = std::max(g, 0.01);
                update(i, c) = momentum * update(i, c) - lr * g * grad(i, c);
            }
        y += update;
        y.rowwise() -= y.colwise().mean(); // recentred, as in the reference code
        r.iterations = it + 1;
        if (o.progress && ((it + 1) % o.progressEvery == 0 || it + 1 == o.iterations)) {
            // The KL of the positions just reached: Q's normaliser there (the gradient is recomputed
            // by the next step anyway).
            const double zNow = gradient(1.0);
            if (!o.progress(it + 1, o.iterations, klOf(zNow))) {
                r.cancelled = true;
                break;
            }
        }
    }
    // The final KL at the final positions.
    z = gradient(1.0);
    r.kl = klOf(z);
    r.points = y;
    r.optimiseSeconds = secondsSince(t);
    return r;
}

} // namespace

Result<Eigen::MatrixX2d> placeOnEmbedding(
    const Eigen::MatrixXf& data, const Eigen::MatrixX2d& embedded, const Eigen::MatrixXf& added, double perplexity)
{
    const int n = int(data.rows());
    if (embedded.rows() != n || n < 1)
        return makeError(Error::Kind::Usage, "placeOnEmbedding: the embedding has another number of points");
    if (added.rows() > 0 && added.cols() != data.cols())
        return makeError(Error::Kind::Usage,
            "placeOnEmbedding: the new points have " + std::to_string(added.cols()) + " dimensions, not "
                + std::to_string(data.cols()));
    if (!data.allFinite() || !embedded.allFinite() || !added.allFinite())
        return makeError(Error::Kind::Usage, "placeOnEmbedding: a NaN or infinite value");
    if (!(perplexity > 0) || perplexity > n)
        return makeError(Error::Kind::Usage, "placeOnEmbedding: the perplexity must be in (0, N]");
    const int k = std::min(n, int(3 * perplexity + 1));
    const Eigen::MatrixXd x = data.cast<double>();
    Eigen::MatrixX2d out(added.rows(), 2);
    std::vector<int> order(static_cast<std::size_t>(n));
    std::vector<double> d2(static_cast<std::size_t>(n)), near(static_cast<std::size_t>(k)),
        p(static_cast<std::size_t>(k));
    for (int a = 0; a < int(added.rows()); ++a) {
        const Eigen::RowVectorXd q = added.row(a).cast<double>();
        for (int j = 0; j < n; ++j)
            d2[std::size_t(j)] = (x.row(j) - q).squaredNorm();
        std::iota(order.begin(), order.end(), 0);
        auto closer = [&](int i, int j) {
            return d2[std::size_t(i)] < d2[std::size_t(j)] || (d2[std::size_t(i)] == d2[std::size_t(j)] && i < j);
        };
        std::partial_sort(order.begin(), order.begin() + k, order.end(), closer);
        for (int m = 0; m < k; ++m)
            near[std::size_t(m)] = d2[std::size_t(order[std::size_t(m)])];
        calibrateRow(near.data(), k, perplexity, p.data());
        Eigen::RowVector2d y = Eigen::RowVector2d::Zero();
        for (int m = 0; m < k; ++m)
            y += p[std::size_t(m)] * embedded.row(order[std::size_t(m)]);
        out.row(a) = y;
    }
    return out;
}

Result<double> trustworthiness(const Eigen::MatrixXf& data, const Eigen::MatrixXd& embedded, int k)
{
    const int n = int(data.rows());
    if (embedded.rows() != n)
        return makeError(Error::Kind::Usage, "trustworthiness: the embedding has another number of points");
    if (k < 1 || 2 * k >= n)
        return makeError(Error::Kind::Usage,
            "trustworthiness needs 1 <= k < N / 2; got k = " + std::to_string(k) + " for N = " + std::to_string(n));
    const Eigen::MatrixXd x = data.cast<double>();
    const Eigen::VectorXd norms = x.rowwise().squaredNorm();
    const Eigen::VectorXd enorms = embedded.rowwise().squaredNorm();
    double sum = 0;
    constexpr int kBlock = 256;
    std::vector<int> order(static_cast<std::size_t>(n));
    for (int r0 = 0; r0 < n; r0 += kBlock) {
        const int r1 = std::min(n, r0 + kBlock);
        const Eigen::MatrixXd d = squaredDistances(x, norms, r0, r1);
        const Eigen::MatrixXd de = squaredDistances(embedded, enorms, r0, r1);
        for (int i = r0; i < r1; ++i) {
            const auto row = de.row(i - r0);
            std::iota(order.begin(), order.end(), 0);
            std::swap(order[std::size_t(i)], order.back());
            auto closer = [&](int a, int c) { return row(a) < row(c) || (row(a) == row(c) && a < c); };
            std::nth_element(order.begin(), order.begin() + (k - 1), order.end() - 1, closer);
            for (int m = 0; m < k; ++m) {
                const int j = order[std::size_t(m)];
                // j's rank among i's neighbours in the data (1 = nearest), ties by index.
                int rank = 1;
                const double dij = d(i - r0, j);
                for (int l = 0; l < n; ++l)
                    if (l != i && l != j && (d(i - r0, l) < dij || (d(i - r0, l) == dij && l < j)))
                        ++rank;
                if (rank > k)
                    sum += rank - k;
            }
        }
    }
    return 1 - sum * 2.0 / (double(n) * k * (2.0 * n - 3.0 * k - 1.0));
}

} // namespace ms::model
