// Stylization quality on real clips through `motionstyle stylize --batch` with the shipped models, in
// the three ways an animator asks for a style (a label, a walk of another style as the reference, a
// prior draw), measured with model/motion_measures.h against the content:
//   laterality   every one-hand test clip of dataset-2 (wave and raise-up, left and right; the split
//                rule's test split): each hand's peak height between the content's and the mean peak
//                of the real clips of the target style and action (an elderly wave is about 40 cm
//                lower than a normal one), within 10 cm beyond either; for the prior, whose style
//                has no name, between the content's and every real style's, within 10 cm. The real
//                clips' figures come from the training split, not from the stylizer. A one-hand action
//                stays one-handed, and the raised hand stays raised;
//   path         the walks of dataset-2's and dataset-1's test splits and CMU 01_01-01_03 (those of
//                them Debian's assimp-testmodels has): the heading of travel within 20 degrees of the
//                content's at every second the content travels, the path 0.6-1.6x as long.
// Every clip's figures are printed, then the test fails if any clip misses. Needs MS_DATA_TESTS=1 and
// ../shared/data (CTest label "quality"; see tests/model/CMakeLists.txt for when it runs).
// MS_QUALITY_CLIPS=N keeps N of each case's contents, evenly spread over the sorted list (a quick look
// on a busy machine; the targets hold on every clip only without it).

#include "test_utils.h"

#include "model/dataset.h"
#include "model/features.h"
#include "model/motion_measures.h"

#include "io/clip_file.h"

#include <QtTest>

#include <cmath>
#include <fstream>
#include <map>
#include <set>

using namespace ms;
using namespace ms::model;

namespace {

// The targets.
constexpr double kHandPeakToleranceCm = 10;
constexpr double kMaxHeadingDeviationDeg = 20;
constexpr double kMinPathRatio = 0.6, kMaxPathRatio = 1.6;

// The style sources: the label and the reference walk of a style other than the content's.
constexpr const char* kTargetStyle = "elderly";
constexpr const char* kTargetStyleOfElderly = "active";

QString q(const std::filesystem::path& p)
{
    return QString::fromStdString(p.string());
}

struct Content {
    std::filesystem::path file;
    std::string name, style, action;
};

// One way of asking for a style, for the contents of one style group.
struct Request {
    std::string setting; // "label", "reference", "prior"
    QStringList args; // the style source of `stylize`
};

// The test clips of a Bandai-Namco folder whose action passes `keep`.
template <typename Keep> std::vector<Content> testClips(const std::filesystem::path& folder, Keep keep)
{
    std::vector<Content> out;
    Result<std::vector<ClipEntry>> entries = scanInputs({ folder });
    if (!entries)
        qFatal("%s", entries.error().message.c_str());
    for (const ClipEntry& e : *entries)
        if (e.split == Split::Test && keep(e.content))
            out.push_back({ e.file, e.name, e.style, e.content });
    return out;
}

std::string targetStyleFor(const Content& c)
{
    return c.style == kTargetStyle ? kTargetStyleOfElderly : kTargetStyle;
}

// The first dataset-2 test walk of `style` (by name): the reference of contents of other styles.
std::filesystem::path referenceWalk(const std::string& style)
{
    const std::vector<Content> walks = testClips(
        test::sharedData() / "bandai-namco" / "dataset-2", [](const std::string& a) { return a == "walk"; });
    for (const Content& w : walks)
        if (w.style == style)
            return w.file;
    qFatal("no dataset-2 test walk of style %s", style.c_str());
}

// The results of `contents` for every setting: setting -> content name -> result file. One
// `stylize --batch` per setting and target style (the models load once per batch); --force, so that
// results of earlier models are never measured.
std::map<std::string, std::map<std::string, std::filesystem::path>> stylizeAll(
    const std::vector<Content>& contents, const std::filesystem::path& dir)
{
    std::map<std::string, std::map<std::string, std::filesystem::path>> results;
    std::map<std::string, std::vector<const Content*>> byTarget;
    for (const Content& c : contents)
        byTarget[targetStyleFor(c)].push_back(&c);
    std::vector<std::pair<Request, std::vector<const Content*>>> batches;
    for (const auto& [target, list] : byTarget) {
        batches.push_back({ { "label", { "--label", QString::fromStdString(target) } }, list });
        batches.push_back({ { "reference", { "--reference", q(referenceWalk(target)) } }, list });
    }
    std::vector<const Content*> all;
    for (const Content& c : contents)
        all.push_back(&c);
    batches.push_back({ { "prior", { "--prior" } }, all });

    int index = 0;
    for (const auto& [request, list] : batches) {
        const std::filesystem::path out = dir / (request.setting + "-" + std::to_string(index++));
        std::filesystem::remove_all(out);
        std::filesystem::create_directories(out);
        const std::filesystem::path listFile = out / "contents.txt";
        {
            std::ofstream f(listFile);
            for (const Content* c : list)
                f << std::filesystem::absolute(c->file).string() << "\n";
        }
        QStringList args { "stylize", "--batch", q(listFile) };
        args << request.args << "-o" << q(out / "results") << "--force";
        const test::ProcessRun r = test::runProcess(MS_CLI, args, 3600000);
        if (r.exitCode != 0)
            qFatal("motionstyle %s failed (%d): %s", qPrintable(args.join(' ')), r.exitCode, r.err.constData());
        std::map<std::string, std::filesystem::path> byStem;
        for (const auto& e : std::filesystem::recursive_directory_iterator(out / "results"))
            if (e.is_regular_file() && e.path().extension() == ".bvh")
                byStem[e.path().stem().string()] = e.path();
        for (const Content* c : list) {
            const auto it = byStem.lower_bound(c->name + "_");
            if (it == byStem.end() || it->first.rfind(c->name + "_", 0) != 0)
                qFatal("no result of %s in %s", c->name.c_str(), (out / "results").string().c_str());
            results[request.setting][c->name] = it->second;
        }
    }
    return results;
}

io::Clip readOrDie(const std::filesystem::path& f)
{
    Result<io::Clip> c = io::readClip(f);
    if (!c)
        qFatal("%s", toDisplayString(c.error()).c_str());
    return std::move(*c);
}

HandPeaks peaksOf(const std::filesystem::path& f)
{
    Result<JointTrack> t = modelJointTrack(readOrDie(f));
    if (!t)
        qFatal("%s: %s", f.string().c_str(), toDisplayString(t.error()).c_str());
    return handPeakHeights(*t);
}

// How high real clips raise each hand, per action and style: the mean peaks of dataset-2's training
// clips of the one-hand actions.
struct StylePeaks {
    std::map<std::string, std::map<std::string, HandPeaks>> mean; // action -> style -> mean peaks

    // The lowest and highest of the content's peaks and the real peaks of `styles` of its action.
    std::pair<HandPeaks, HandPeaks> range(
        const std::string& action, const HandPeaks& content, const std::vector<std::string>& styles) const
    {
        HandPeaks lo = content, hi = content;
        for (const std::string& style : styles) {
            const HandPeaks& p = mean.at(action).at(style);
            lo = { std::min(lo.left, p.left), std::min(lo.right, p.right) };
            hi = { std::max(hi.left, p.left), std::max(hi.right, p.right) };
        }
        return { lo, hi };
    }
    std::vector<std::string> styles(const std::string& action) const
    {
        std::vector<std::string> out;
        for (const auto& [style, p] : mean.at(action))
            out.push_back(style);
        return out;
    }
};

StylePeaks realStylePeaks(const std::filesystem::path& folder, const std::set<std::string>& actions)
{
    StylePeaks out;
    std::map<std::string, std::map<std::string, int>> count;
    Result<std::vector<ClipEntry>> entries = scanInputs({ folder });
    if (!entries)
        qFatal("%s", entries.error().message.c_str());
    for (const ClipEntry& e : *entries) {
        if (e.split != Split::Train || !actions.count(e.content) || e.style.empty())
            continue;
        const HandPeaks p = peaksOf(e.file);
        HandPeaks& m = out.mean[e.content][e.style];
        m.left += p.left;
        m.right += p.right;
        ++count[e.content][e.style];
    }
    for (auto& [action, styles] : out.mean)
        for (auto& [style, m] : styles) {
            m.left /= count[action][style];
            m.right /= count[action][style];
        }
    return out;
}

// `contents` thinned to MS_QUALITY_CLIPS of them, evenly spaced, when that is set.
std::vector<Content> thinned(std::vector<Content> contents)
{
    const int keep = qEnvironmentVariableIntValue("MS_QUALITY_CLIPS");
    if (keep <= 0 || std::size_t(keep) >= contents.size())
        return contents;
    std::vector<Content> out;
    for (int i = 0; i < keep; ++i)
        out.push_back(contents[std::size_t(i) * contents.size() / std::size_t(keep)]);
    qInfo("MS_QUALITY_CLIPS: %d of %zu contents", keep, contents.size());
    return out;
}

bool dataPresent()
{
    return qgetenv("MS_DATA_TESTS") == "1"
        && std::filesystem::exists(test::sharedData() / "bandai-namco" / "dataset-2");
}

} // namespace

class TestQuality : public QObject
{
    Q_OBJECT

private slots:
    void oneHandActionsKeepTheirHands();
    void pathsAreKept();
};

void TestQuality::oneHandActionsKeepTheirHands()
{
    if (!dataPresent())
        QSKIP("Bandai-Namco data test: run with MS_DATA_TESTS=1 and ../shared/data");
    const std::vector<Content> contents
        = thinned(testClips(test::sharedData() / "bandai-namco" / "dataset-2", [](const std::string& a) {
              return a == "wave-left-hand" || a == "wave-right-hand" || a == "raise-up-left-hand"
                  || a == "raise-up-right-hand";
          }));
    QVERIFY(contents.size() >= 4);
    const auto results = stylizeAll(contents, test::outputDir("tst_quality") / "laterality");
    const StylePeaks real = realStylePeaks(test::sharedData() / "bandai-namco" / "dataset-2",
        { "wave-left-hand", "wave-right-hand", "raise-up-left-hand", "raise-up-right-hand" });
    int checked = 0, missed = 0;
    std::map<std::string, int> missedBy;
    for (const Content& c : contents) {
        const bool left = c.action.find("left") != std::string::npos;
        const HandPeaks want = peaksOf(c.file);
        for (const auto& [setting, files] : results) {
            const HandPeaks got = peaksOf(files.at(c.name));
            // Where each hand may peak: between the content and the real clips of the target style
            // (for the prior, of every style), widened by the tolerance.
            const auto [lo, hi] = real.range(c.action, want,
                setting == "prior" ? real.styles(c.action) : std::vector<std::string> { targetStyleFor(c) });
            const double raised = left ? got.left - want.left : got.right - want.right;
            const double other = left ? got.right - want.right : got.left - want.left;
            const double raisedLo = (left ? lo.left - want.left : lo.right - want.right) - kHandPeakToleranceCm;
            const double raisedHi = (left ? hi.left - want.left : hi.right - want.right) + kHandPeakToleranceCm;
            const double otherLo = (left ? lo.right - want.right : lo.left - want.left) - kHandPeakToleranceCm;
            const double otherHi = (left ? hi.right - want.right : hi.left - want.left) + kHandPeakToleranceCm;
            const bool ok = raised >= raisedLo && raised <= raisedHi && other >= otherLo && other <= otherHi;
            qInfo("laterality %s %-9s raised hand %6.1f -> %6.1f cm (%+6.1f, allowed %+.1f to %+.1f), other hand "
                  "%6.1f -> %6.1f cm (%+6.1f, allowed %+.1f to %+.1f)%s",
                c.name.c_str(), setting.c_str(), left ? want.left : want.right, left ? got.left : got.right, raised,
                raisedLo, raisedHi, left ? want.right : want.left, left ? got.right : got.left, other, otherLo, otherHi,
                ok ? "" : "  MISSED");
            ++checked;
            if (!ok) {
                ++missed;
                ++missedBy[setting];
            }
        }
    }
    QString summary = QString("%1 of %2 results keep both hands within %3 cm of the real styles' heights")
                          .arg(checked - missed)
                          .arg(checked)
                          .arg(kHandPeakToleranceCm);
    for (const auto& [setting, n] : missedBy)
        summary += QString("; %1: %2 missed").arg(QString::fromStdString(setting)).arg(n);
    qInfo("%s", qPrintable(summary));
    QVERIFY2(missed == 0, qPrintable(summary));
}

void TestQuality::pathsAreKept()
{
    if (!dataPresent())
        QSKIP("Bandai-Namco data test: run with MS_DATA_TESTS=1 and ../shared/data");
    const auto isWalk = [](const std::string& a) { return a == "walk"; };
    std::vector<Content> contents = testClips(test::sharedData() / "bandai-namco" / "dataset-2", isWalk);
    const std::vector<Content> d1 = testClips(test::sharedData() / "bandai-namco" / "dataset-1", isWalk);
    QVERIFY(contents.size() >= 2 && !d1.empty());
    contents.insert(contents.end(), d1.begin(), d1.end());
    for (const char* cmu : { "01_01", "01_02", "01_03" }) {
        const std::filesystem::path f = test::assimpModels() / "BVH" / (std::string(cmu) + ".bvh");
        if (std::filesystem::exists(f))
            contents.push_back({ f, cmu, "", "" });
        else
            qInfo("path: no %s in assimp-testmodels, not checked", f.string().c_str());
    }
    contents = thinned(contents);
    const auto results = stylizeAll(contents, test::outputDir("tst_quality") / "path");
    int checked = 0, missed = 0;
    std::map<std::string, int> missedBy;
    for (const Content& c : contents) {
        const GroundPath want = hipsGroundPath(readOrDie(c.file));
        for (const auto& [setting, files] : results) {
            const GroundPath got = hipsGroundPath(readOrDie(files.at(c.name)));
            const HeadingDeviation d = maxHeadingDeviation(want, got);
            const std::optional<double> ratio = pathLengthRatio(want, got);
            const bool ok = d.maxDegrees <= kMaxHeadingDeviationDeg
                && (!ratio || (*ratio >= kMinPathRatio && *ratio <= kMaxPathRatio));
            qInfo("path %s %-9s heading off by at most %5.1f deg (second %d of %d compared), path %.2f m -> %.2f m "
                  "(%s)%s",
                c.name.c_str(), setting.c_str(), d.maxDegrees, d.worstSecond, d.seconds, pathLength(want),
                pathLength(got), ratio ? qPrintable(QString::number(*ratio, 'f', 2) + "x") : "content does not travel",
                ok ? "" : "  MISSED");
            ++checked;
            if (!ok) {
                ++missed;
                ++missedBy[setting];
            }
        }
    }
    QString summary = QString("%1 of %2 results keep the heading within %3 deg and the path length %4-%5x")
                          .arg(checked - missed)
                          .arg(checked)
                          .arg(kMaxHeadingDeviationDeg)
                          .arg(kMinPathRatio)
                          .arg(kMaxPathRatio);
    for (const auto& [setting, n] : missedBy)
        summary += QString("; %1: %2 missed").arg(QString::fromStdString(setting)).arg(n);
    qInfo("%s", qPrintable(summary));
    QVERIFY2(missed == 0, qPrintable(summary));
}

QTEST_GUILESS_MAIN(TestQuality)
#include "tst_quality.moc"
