// Data-parallel training (`motionstyle train ... --distributed`) on loopback, with the processes
// started here in torchrun style: the launcher's environment is read as documented, two ranks with
// half the batch each follow one process with the whole batch (same seed), only rank 0 writes files,
// --resume works, and a rank whose peer never arrives fails within the timeout. With MS_SLURM_TESTS=1
// the same under `srun -n 2` on a single-node Slurm on loopback.

#include "../test_utils.h"
#include "generated_clip.h"
#include "io/bvh.h"
#include "model/distributed.h"
#include "model/model_file.h"
#include "model_weights.h"

#include <QElapsedTimer>
#include <QProcess>
#include <QProcessEnvironment>
#include <QRegularExpression>
#include <QTest>

#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <map>

namespace {

struct Run {
    int code = -1;
    QString out, err;
};

QString q(const std::filesystem::path& p)
{
    return QString::fromStdString(p.string());
}

// A TCP port that is free on loopback right now (bound to port 0, then released).
int freePort()
{
    const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a {};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    a.sin_port = 0;
    socklen_t len = sizeof a;
    int port = 0;
    if (::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0
        && ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) == 0)
        port = ntohs(a.sin_port);
    ::close(fd);
    return port;
}

// Starts `world` ranks of `motionstyle` (rank r gets args + extra[r]) with torchrun-style variables
// and waits for all of them.
std::vector<Run> runRanks(
    int world, const QStringList& args, const std::vector<QStringList>& extra = {}, int timeoutMs = 300000)
{
    const int port = freePort();
    std::vector<std::unique_ptr<QProcess>> procs;
    for (int r = 0; r < world; ++r) {
        auto p = std::make_unique<QProcess>();
        QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
        for (const char* k : { "SLURM_PROCID", "SLURM_NTASKS", "SLURM_JOB_ID", "SLURM_STEP_NODELIST" })
            env.remove(k);
        env.insert("RANK", QString::number(r));
        env.insert("LOCAL_RANK", QString::number(r));
        env.insert("WORLD_SIZE", QString::number(world));
        env.insert("MASTER_ADDR", "127.0.0.1");
        env.insert("MASTER_PORT", QString::number(port));
        p->setProcessEnvironment(env);
        p->start(MS_CLI, args + (std::size_t(r) < extra.size() ? extra[std::size_t(r)] : QStringList {}));
        procs.push_back(std::move(p));
    }
    std::vector<Run> runs(std::size_t(world), Run {});
    for (int r = 0; r < world; ++r) {
        QProcess& p = *procs[std::size_t(r)];
        if (!p.waitForFinished(timeoutMs)) {
            p.kill();
            p.waitForFinished();
            continue;
        }
        runs[std::size_t(r)] = { p.exitCode(), QString::fromUtf8(p.readAllStandardOutput()),
            QString::fromUtf8(p.readAllStandardError()) };
    }
    return runs;
}

Run runOne(const QStringList& args, int timeoutMs = 300000)
{
    QProcess p;
    QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
    for (const char* k : { "RANK", "WORLD_SIZE", "MASTER_ADDR", "MASTER_PORT", "SLURM_PROCID", "SLURM_NTASKS" })
        env.remove(k);
    p.setProcessEnvironment(env);
    p.start(MS_CLI, args);
    if (!p.waitForFinished(timeoutMs))
        return {};
    return { p.exitCode(), QString::fromUtf8(p.readAllStandardOutput()), QString::fromUtf8(p.readAllStandardError()) };
}

// The training loss of every step from the progress lines (--log-every 1).
std::map<int, double> lossCurve(const QString& out)
{
    std::map<int, double> curve;
    static const QRegularExpression re(R"(step (\d+)/\d+\s+loss ([-+0-9.eE]+))");
    for (auto it = re.globalMatch(out); it.hasNext();) {
        const QRegularExpressionMatch m = it.next();
        curve[m.captured(1).toInt()] = m.captured(2).toDouble();
    }
    return curve;
}

const char* const kLauncherVariables[] = { "RANK", "WORLD_SIZE", "MASTER_ADDR", "MASTER_PORT", "LOCAL_RANK",
    "SLURM_PROCID", "SLURM_NTASKS", "SLURM_LOCALID", "SLURM_JOB_ID", "SLURM_STEP_ID", "SLURM_STEP_NUM_NODES",
    "SLURM_STEP_NODELIST", "SLURM_JOB_NODELIST", "SLURM_LAUNCH_NODE_IPADDR" };

} // namespace

class TestDistributed : public QObject
{
    Q_OBJECT
private slots:
    void initTestCase();
    void slurmHostList();
    void environment_data();
    void environment();
    void twoRanksFollowOneProcess_data();
    void twoRanksFollowOneProcess();
    void onlyRankZeroWritesAndResumes();
    void missingPeerFailsWithinTheTimeout();
    void lostPeerFailsTheOthers();
    void srunMatchesOneProcess();

private:
    std::filesystem::path m_dir;
    QStringList m_data; // --data and --cache
};

void TestDistributed::initTestCase()
{
    // The srun entry has a folder of its own: ctest may run both entries at once.
    m_dir = test::outputDir(qgetenv("MS_SLURM_TESTS") == "1" ? "tst_distributed_srun" : "tst_distributed");
    std::filesystem::remove_all(m_dir);
    std::filesystem::create_directories(m_dir / "clips");
    std::ofstream manifest(m_dir / "manifest.csv");
    manifest << "file,content,style\n";
    for (int i = 0; i < 24; ++i) {
        const std::string name = "gen_" + std::to_string(i);
        QVERIFY(io::writeBvh(generatedClip(48 + 3 * i, 0.01 * (i % 7) - 0.03, i % 5 == 0, unsigned(i)),
            m_dir / "clips" / (name + ".bvh"))
                    .ok());
        manifest << "clips/" << name << ".bvh,walk," << (i % 2 ? "happy" : "sad") << "\n";
    }
    manifest.close();
    m_data = QStringList { "--data", q(m_dir / "manifest.csv"), "--cache", q(m_dir / "cache"), "--threads", "1" };
}

void TestDistributed::slurmHostList()
{
    QCOMPARE(model::firstSlurmHost("node07"), std::string("node07"));
    QCOMPARE(model::firstSlurmHost("node[03-05,9],gpu1"), std::string("node03"));
    QCOMPARE(model::firstSlurmHost("gpu1,node[03-05]"), std::string("gpu1"));
    QCOMPARE(model::firstSlurmHost("rack[2,4]-n[10-11]"), std::string("rack2-n10"));
}

void TestDistributed::environment_data()
{
    QTest::addColumn<QStringList>("vars");
    QTest::addColumn<QString>("expected"); // "rank/world addr:port launcher" or an error's words
    QTest::addRow("nothing set") << QStringList {} << "none of them is set";
    QTest::addRow("torchrun") << QStringList { "RANK=1", "WORLD_SIZE=2", "MASTER_ADDR=10.0.0.5", "MASTER_PORT=29501",
        "LOCAL_RANK=1" } << "1/2 10.0.0.5:29501 torchrun";
    QTest::addRow("torchrun without port")
        << QStringList { "RANK=0", "WORLD_SIZE=2", "MASTER_ADDR=h" } << "MASTER_PORT not set";
    QTest::addRow("empty port") << QStringList { "RANK=0", "WORLD_SIZE=2", "MASTER_ADDR=h", "MASTER_PORT=" }
                                << "MASTER_PORT is set but empty";
    QTest::addRow("port 0") << QStringList { "RANK=0", "WORLD_SIZE=2", "MASTER_ADDR=h", "MASTER_PORT=0" }
                            << "not an integer from 1 to 65535";
    QTest::addRow("rank past world") << QStringList { "RANK=2", "WORLD_SIZE=2", "MASTER_ADDR=h", "MASTER_PORT=5" }
                                     << "ranks go from 0 to 1";
    QTest::addRow("rank not a number") << QStringList { "RANK=one", "WORLD_SIZE=2", "MASTER_ADDR=h", "MASTER_PORT=5" }
                                       << "RANK is 'one'";
    // One node: loopback; the port is 20000 + (job id mod 1000) * 10 + step id mod 10 = 20000 + 2420 + 3.
    QTest::addRow("srun, one node") << QStringList { "SLURM_PROCID=1", "SLURM_NTASKS=2", "SLURM_JOB_ID=4242",
        "SLURM_STEP_ID=3", "SLURM_STEP_NUM_NODES=1", "SLURM_STEP_NODELIST=n[1-2]" }
                                    << "1/2 127.0.0.1:22423 slurm";
    QTest::addRow("srun, two nodes") << QStringList { "SLURM_PROCID=3", "SLURM_NTASKS=4", "SLURM_JOB_ID=7",
        "SLURM_STEP_NUM_NODES=2", "SLURM_STEP_NODELIST=gpu[07-08]", "SLURM_LAUNCH_NODE_IPADDR=10.9.9.9" }
                                     << "3/4 gpu07:20070 slurm";
    QTest::addRow("srun, overrides") << QStringList { "SLURM_PROCID=0", "SLURM_NTASKS=2", "SLURM_STEP_NUM_NODES=2",
        "SLURM_STEP_NODELIST=gpu[07-08]", "MASTER_ADDR=head", "MASTER_PORT=1234" }
                                     << "0/2 head:1234 slurm";
    QTest::addRow("srun, launch address only") << QStringList { "SLURM_PROCID=0", "SLURM_NTASKS=2", "SLURM_JOB_ID=9",
        "SLURM_LAUNCH_NODE_IPADDR=10.1.2.3" } << "0/2 10.1.2.3:20090 slurm";
    QTest::addRow("srun without tasks") << QStringList { "SLURM_PROCID=0" } << "SLURM_NTASKS not set";
    QTest::addRow("srun without port") << QStringList { "SLURM_PROCID=0", "SLURM_NTASKS=2", "SLURM_STEP_NUM_NODES=1" }
                                       << "needs MASTER_PORT or SLURM_JOB_ID";
    QTest::addRow("torchrun wins") << QStringList { "RANK=0", "WORLD_SIZE=1", "MASTER_ADDR=a", "MASTER_PORT=5",
        "SLURM_PROCID=3", "SLURM_NTASKS=4" }
                                   << "0/1 a:5 torchrun";
}

void TestDistributed::environment()
{
    QFETCH(QStringList, vars);
    QFETCH(QString, expected);
    for (const char* k : kLauncherVariables)
        qunsetenv(k);
    for (const QString& v : vars) {
        const qsizetype eq = v.indexOf('=');
        qputenv(v.left(eq).toUtf8().constData(), v.mid(eq + 1).toUtf8());
    }
    const Result<model::DistributedEnv> env = model::distributedEnvFromEnvironment();
    for (const char* k : kLauncherVariables)
        qunsetenv(k);
    if (expected.contains('/')) {
        QVERIFY2(env.ok(), env.ok() ? "" : env.error().message.c_str());
        QCOMPARE(QString("%1/%2 %3:%4 %5")
                     .arg(env->rank)
                     .arg(env->worldSize)
                     .arg(QString::fromStdString(env->masterAddr))
                     .arg(env->masterPort)
                     .arg(QString::fromStdString(env->launcher)),
            expected);
    } else {
        QVERIFY(!env.ok());
        QVERIFY2(QString::fromStdString(env.error().message).contains(expected), env.error().message.c_str());
    }
}

void TestDistributed::twoRanksFollowOneProcess_data()
{
    QTest::addColumn<QStringList>("args");
    QTest::addColumn<double>("lr"); // the kind's default learning rate
    const QStringList ae { "--latent", "16", "--hidden1", "32", "--hidden2", "32", "--windows", "32,16" };
    QTest::addRow("ae") << (QStringList { "train", "ae" } + ae) << 1e-4;
    QTest::addRow("vae") << (QStringList { "train", "ae", "--vae" } + ae) << 1e-4;
    QTest::addRow("gmr") << (QStringList { "train", "gmr" } + ae) << 2e-4;
    QTest::addRow("stylizer") << QStringList { "train", "stylizer", "--hidden1", "16", "--window", "32" } << 1e-4;
    QTest::addRow("classifier") << QStringList { "train", "classifier", "--target", "style", "--widths", "16,16",
        "--min-window", "16", "--max-window", "32" }
                                << 2e-4;
}

// The ranks draw the same global batch and the same noise (dropout, sampling) as the one process, so
// the only difference is the order of float sums (each rank's half-batch gradient, then the
// allreduce). Measured over 100 steps (docs/benchmarks.md): the printed losses agree to 1.7e-5
// relative at worst (the stylizer; all others to the last printed digit), the weights to 0.4 to 4.2
// Adam steps (lr). The bounds are about 10 times and 5 times that: 2e-4 relative on every step's loss
// and 20 lr on every weight. A different seed is far outside both.
void TestDistributed::twoRanksFollowOneProcess()
{
    QFETCH(QStringList, args);
    QFETCH(double, lr);
    constexpr double kLossTolerance = 2e-4;
    const double weightTolerance = 20 * lr;
    const std::filesystem::path dir = m_dir / QTest::currentDataTag();
    std::filesystem::create_directories(dir);
    QStringList extra;
    if (args[1] == "stylizer") { // on a small autoencoder of its own
        const Run ae = runOne(QStringList { "train", "ae", "--out", q(dir / "ae.msm"), "--steps", "20", "--latent",
                                  "16", "--hidden1", "32", "--hidden2", "32", "--windows", "32,16" }
            + m_data);
        QVERIFY2(ae.code == 0, qPrintable(ae.err));
        extra = QStringList { "--ae", q(dir / "ae.msm") };
    }
    const QStringList common = args + extra + m_data
        + QStringList { "--steps", "100", "--batch", "8", "--log-every", "1", "--validate-every", "50" };
    QElapsedTimer timer;
    timer.start();
    const Run one = runOne(common + QStringList { "--seed", "3", "--out", q(dir / "one.msm") });
    const qint64 oneMs = timer.restart();
    QVERIFY2(one.code == 0, qPrintable(one.err));
    const std::vector<Run> two
        = runRanks(2, common + QStringList { "--seed", "3", "--out", q(dir / "two.msm"), "--distributed" });
    const qint64 twoMs = timer.elapsed();
    QVERIFY2(two[0].code == 0, qPrintable(two[0].err));
    QVERIFY2(two[1].code == 0, qPrintable(two[1].err));
    QVERIFY2(two[0].out.contains("distributed: rank 0 of 2 (torchrun environment)"), qPrintable(two[0].out));
    QVERIFY2(two[0].out.contains("2 ranks of 4 items"), qPrintable(two[0].out));
    QVERIFY2(two[0].out.contains("allreduce"), qPrintable(two[0].out));

    // Relative difference of two curves at every step, less the rounding of the printed decimals.
    auto worstDifference = [](const std::map<int, double>& a, const std::map<int, double>& b, int* where) {
        double worst = 0;
        for (const auto& [step, loss] : a) {
            const double other = b.count(step) ? b.at(step) : 0.0;
            const double d = std::max(0.0, std::abs(other - loss) - 5e-5) / std::max(std::abs(loss), 1e-3);
            if (d >= worst) {
                worst = d;
                *where = step;
            }
        }
        return worst;
    };
    const std::map<int, double> a = lossCurve(one.out), b = lossCurve(two[0].out);
    QCOMPARE(int(a.size()), 100);
    QCOMPARE(int(b.size()), 100);
    int step = 0;
    const double worst = worstDifference(a, b, &step);
    double wDiff = 0, wScale = 0;
    QVERIFY(test::weightDifference(dir / "one.msm.last.msm", dir / "two.msm.last.msm", wDiff, wScale));
    qInfo("%s: worst relative loss difference %.2e (step %d: %.5f vs %.5f), weights after 100 steps differ by "
          "%.2e = %.2f lr (max |w| %.2f); 1 process %lld ms, 2 ranks %lld ms",
        QTest::currentDataTag(), worst, step, a.at(step), b.at(step), wDiff, wDiff / lr, wScale, oneMs, twoMs);
    QVERIFY2(worst <= kLossTolerance, qPrintable(QString::number(worst)));
    QVERIFY2(wDiff <= weightTolerance, qPrintable(QString::number(wDiff)));

    // The check has teeth: another seed's run is far from both bounds.
    const Run other = runOne(common + QStringList { "--seed", "4", "--out", q(dir / "other.msm") });
    QVERIFY2(other.code == 0, qPrintable(other.err));
    const double apart = worstDifference(a, lossCurve(other.out), &step);
    QVERIFY(test::weightDifference(dir / "one.msm.last.msm", dir / "other.msm.last.msm", wDiff, wScale));
    qInfo("another seed: loss differs by %.2e, weights by %.2e", apart, wDiff);
    QVERIFY2(apart > 10 * kLossTolerance, qPrintable(QString::number(apart)));
    QVERIFY2(wDiff > 10 * weightTolerance, qPrintable(QString::number(wDiff)));
}

void TestDistributed::onlyRankZeroWritesAndResumes()
{
    const std::filesystem::path dir = m_dir / "files";
    std::filesystem::create_directories(dir / "rank0");
    std::filesystem::create_directories(dir / "rank1");
    // (The first of a repeated option counts: each run adds its own --steps and --batch.)
    const QStringList common = QStringList { "train", "ae", "--latent", "16", "--hidden1", "32", "--hidden2", "32",
        "--windows", "32,16", "--validate-every", "10", "--log-every", "10", "--distributed" }
        + m_data;
    // Each rank is told another --out: rank 1's folder must stay empty.
    std::vector<Run> r = runRanks(2, common + QStringList { "--steps", "20", "--batch", "8" },
        { { "--out", q(dir / "rank0" / "m.msm") }, { "--out", q(dir / "rank1" / "m.msm") } });
    QVERIFY2(r[0].code == 0, qPrintable(r[0].err));
    QVERIFY2(r[1].code == 0, qPrintable(r[1].err));
    for (const char* f : { "m.msm", "m.msm.last.msm", "m.msm.opt.pt", "m.msm.split.csv" })
        QVERIFY2(std::filesystem::exists(dir / "rank0" / f), f);
    QVERIFY(std::filesystem::is_empty(dir / "rank1"));
    QVERIFY(r[0].out.contains("step 20/20"));
    QVERIFY2(r[1].out.isEmpty(), qPrintable(r[1].out)); // one log: rank 0's

    // Both ranks resume from rank 0's checkpoint.
    r = runRanks(
        2, common + QStringList { "--steps", "40", "--batch", "8", "--resume", "--out", q(dir / "rank0" / "m.msm") });
    QVERIFY2(r[0].code == 0, qPrintable(r[0].err));
    QVERIFY2(r[1].code == 0, qPrintable(r[1].err));
    QVERIFY2(r[0].out.contains("resumed from") && r[0].out.contains("at step 20"), qPrintable(r[0].out));
    QVERIFY(r[0].out.contains("step 40/40"));
    Result<model::ModelFile> last = model::loadModelFile(dir / "rank0" / "m.msm.last.msm");
    QVERIFY(last.ok());
    QCOMPARE(last->getInt("train.steps"), 40);
    QCOMPARE(last->getInt("train.ranks"), 2);

    // A global batch the ranks cannot share evenly is refused by both.
    r = runRanks(2, common + QStringList { "--steps", "5", "--batch", "7", "--out", q(dir / "odd.msm") });
    for (const Run& run : r) {
        QVERIFY2(run.code == 1, qPrintable(QString(run.out + run.err).replace("\n", " / ")));
        QVERIFY2(run.err.contains("must be a multiple of the number of ranks (2)"), qPrintable(run.err));
    }
}

void TestDistributed::missingPeerFailsWithinTheTimeout()
{
    const std::filesystem::path dir = m_dir / "alone";
    std::filesystem::create_directories(dir);
    const QStringList args = QStringList { "train", "ae", "--latent", "16", "--hidden1", "32", "--hidden2", "32",
        "--windows", "32,16", "--steps", "5", "--distributed", "--dist-timeout", "3" }
        + m_data;
    for (int rank : { 0, 1 }) {
        // A world of 2 with only this rank started: rank 0 waits for a peer, rank 1 for a server.
        QProcess p;
        QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
        env.insert("RANK", QString::number(rank));
        env.insert("WORLD_SIZE", "2");
        env.insert("MASTER_ADDR", "127.0.0.1");
        env.insert("MASTER_PORT", QString::number(freePort()));
        p.setProcessEnvironment(env);
        QElapsedTimer timer;
        timer.start();
        p.start(MS_CLI, args + QStringList { "--out", q(dir / "m.msm") });
        QVERIFY(p.waitForFinished(120000));
        const double seconds = timer.elapsed() / 1000.0;
        const QString err = QString::fromUtf8(p.readAllStandardError());
        QCOMPARE(p.exitCode(), 1);
        QVERIFY2(err.contains(QString("rank %1 of 2").arg(rank)), qPrintable(err));
        QVERIFY2(err.contains(rank == 0 ? "not every rank arrived" : "rank 0 was not reachable"), qPrintable(err));
        QVERIFY2(err.contains("--dist-timeout"), qPrintable(err));
        QVERIFY2(!err.contains("frame #"), qPrintable(err)); // no stack trace of c10's
        // 3 s of waiting plus reading 24 cached clips: well under the 300 s default.
        QVERIFY2(seconds >= 2.5 && seconds < 30, qPrintable(QString::number(seconds)));
    }
    // No launcher at all: a usage error naming the variables.
    const Run none = runOne(args + QStringList { "--out", q(dir / "m.msm") });
    QCOMPARE(none.code, 2);
    QVERIFY2(none.err.contains("RANK, WORLD_SIZE, MASTER_ADDR and MASTER_PORT"), qPrintable(none.err));
}

// A rank that dies in the middle of a run (SIGKILL: no goodbye) makes the other fail at its next
// allreduce, with a message, instead of waiting forever.
void TestDistributed::lostPeerFailsTheOthers()
{
    const std::filesystem::path dir = m_dir / "lost";
    std::filesystem::create_directories(dir);
    const int port = freePort();
    std::vector<std::unique_ptr<QProcess>> procs;
    for (int r = 0; r < 2; ++r) {
        auto p = std::make_unique<QProcess>();
        QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
        env.insert("RANK", QString::number(r));
        env.insert("WORLD_SIZE", "2");
        env.insert("MASTER_ADDR", "127.0.0.1");
        env.insert("MASTER_PORT", QString::number(port));
        p->setProcessEnvironment(env);
        p->start(MS_CLI,
            QStringList { "train", "ae", "--latent", "16", "--hidden1", "32", "--hidden2", "32", "--windows", "32,16",
                "--steps", "1000000", "--log-every", "10", "--validate-every", "1000000", "--distributed",
                "--dist-timeout", "20", "--out", q(dir / "m.msm") }
                + m_data);
        procs.push_back(std::move(p));
    }
    QProcess& zero = *procs[0];
    QVERIFY(zero.waitForStarted());
    QString out;
    QElapsedTimer timer;
    timer.start();
    while (!out.contains("step 10/") && timer.elapsed() < 120000 && zero.state() == QProcess::Running) {
        zero.waitForReadyRead(1000);
        out += QString::fromUtf8(zero.readAllStandardOutput());
    }
    QVERIFY2(out.contains("step 10/"), qPrintable(out));
    procs[1]->kill();
    procs[1]->waitForFinished();
    timer.restart();
    QVERIFY(zero.waitForFinished(60000));
    const double seconds = timer.elapsed() / 1000.0;
    const QString err = QString::fromUtf8(zero.readAllStandardError());
    QCOMPARE(zero.exitCode(), 1);
    QVERIFY2(err.contains("rank 0 of 2: training failed: a collective with the other ranks failed"), qPrintable(err));
    QVERIFY2(!err.contains("frame #"), qPrintable(err));
    QVERIFY2(seconds < 25, qPrintable(QString::number(seconds))); // at once, or at worst the 20 s timeout
    qInfo("rank 0 failed %.2f s after its peer was killed", seconds);
}

// `srun -n 2 --overcommit` on a single-node Slurm started for the test on loopback
// (tests/cluster/slurm_loopback.sh; needs slurm-wlm, munge and root): Slurm's variables alone place
// the ranks, and the run follows one process like the torchrun-style one (same bounds).
void TestDistributed::srunMatchesOneProcess()
{
    if (qgetenv("MS_SLURM_TESTS") != "1")
        QSKIP("Slurm test: run with MS_SLURM_TESTS=1 (ctest -R tst_distributed_srun)");
    const std::filesystem::path dir = m_dir / "srun";
    std::filesystem::create_directories(dir);
    const QStringList common
        = QStringList { "train", "ae", "--latent", "16", "--hidden1", "32", "--hidden2", "32", "--windows", "32,16",
              "--steps", "100", "--batch", "8", "--seed", "3", "--log-every", "1", "--validate-every", "50" }
        + m_data;
    const Run one = runOne(common + QStringList { "--out", q(dir / "one.msm") });
    QVERIFY2(one.code == 0, qPrintable(one.err));

    QProcess p;
    QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
    for (const char* k : kLauncherVariables)
        env.remove(k);
    p.setProcessEnvironment(env);
    p.start(q(std::filesystem::path(MS_SOURCE_DIR) / "tests" / "cluster" / "slurm_loopback.sh"),
        QStringList { "run", "srun", "-n", "2", "--overcommit", "--kill-on-bad-exit=1", MS_CLI } + common
            + QStringList { "--out", q(dir / "two.msm"), "--distributed", "--dist-timeout", "60" });
    QVERIFY(p.waitForFinished(600000));
    const QString out = QString::fromUtf8(p.readAllStandardOutput());
    const QString err = QString::fromUtf8(p.readAllStandardError());
    if (p.exitCode() == 77)
        QSKIP(qPrintable("no Slurm here: " + err));
    QVERIFY2(p.exitCode() == 0, qPrintable(err));
    QVERIFY2(out.contains("distributed: rank 0 of 2 (slurm environment), rendezvous at 127.0.0.1:"), qPrintable(out));
    QCOMPARE(out.count("step 100/100"), 1); // srun merges the ranks' output: only rank 0 logs

    const std::map<int, double> a = lossCurve(one.out), b = lossCurve(out);
    QCOMPARE(int(b.size()), 100);
    double worst = 0;
    for (const auto& [step, loss] : a)
        worst = std::max(worst,
            std::max(0.0, std::abs((b.count(step) ? b.at(step) : 0.0) - loss) - 5e-5) / std::max(std::abs(loss), 1e-3));
    double wDiff = 0, wScale = 0;
    QVERIFY(test::weightDifference(dir / "one.msm.last.msm", dir / "two.msm.last.msm", wDiff, wScale));
    qInfo("srun: worst relative loss difference %.2e, weights differ by %.2e", worst, wDiff);
    QVERIFY(worst <= 2e-4);
    QVERIFY(wDiff <= 20 * 1e-4);
}

QTEST_GUILESS_MAIN(TestDistributed)
#include "tst_distributed.moc"
