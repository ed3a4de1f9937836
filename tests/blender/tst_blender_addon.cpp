// The MotionStyle add-on in Blender 3.4 (Debian's `blender`, headless): addon_session.py installs the
// packed zip, imports CMU 01_01 with Blender's own BVH importer, and runs the add-on's operator three
// times: with a broken reference file, cancelled while the command line runs, and with label 'elderly',
// 2 samples, seed 1. The checks here use their own means: our BVH reader and forward kinematics on
// the files, `motionstyle stylize` run again by this test on the clip the add-on exported, and
// Blender's BVH axes written out (file Y up -> Blender Z up: (x, y, z) -> (x, -z, y)). Skipped where
// `blender` is not installed.

#include "io/clip_file.h"
#include "io/kinematics.h"
#include "test_utils.h"

#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QObject>
#include <QProcess>
#include <QProcessEnvironment>
#include <QStandardPaths>
#include <QTest>

#include <algorithm>
#include <string>
#include <vector>

using namespace ms;
using namespace ms::io;

namespace {

std::filesystem::path addonZip()
{
    return MS_BLENDER_DIR "/motionstyle_blender.zip";
}

Eigen::Vector3d toBlender(const Eigen::Vector3d& p)
{
    return { p.x(), -p.z(), p.y() };
}

Eigen::Vector3d vec(const QJsonValue& v)
{
    const QJsonArray a = v.toArray();
    return { a[0].toDouble(), a[1].toDouble(), a[2].toDouble() };
}

// The 4x4 matrix_world rows Blender reported, as an affine transform.
Eigen::Affine3d affine(const QJsonValue& rows)
{
    Eigen::Matrix4d m;
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c)
            m(r, c) = rows.toArray()[r].toArray()[c].toDouble();
    return Eigen::Affine3d(m);
}

QString names(const QJsonValue& list)
{
    QStringList out;
    for (const QJsonValue& v : list.toArray())
        out << v.toString();
    return out.join(", ");
}

// The worst distance, over the reported frames and the clip's joints (end sites have no bone), between
// Blender's world positions and the clip's own mapped by `place`; the frames are Blender's, the clip's
// first frame at `firstFrame`.
template <class Place>
double worstDistance(const Clip& clip, const QJsonObject& byFrame, int firstFrame, Place place, QString* where)
{
    double worst = 0;
    for (auto it = byFrame.begin(); it != byFrame.end(); ++it) {
        const int frame = it.key().toInt() - firstFrame;
        const GlobalPose pose = forwardKinematics(clip, frame);
        const QJsonObject bones = it.value().toObject();
        for (int j = 0; j < clip.skeleton.size(); ++j) {
            const Joint& joint = clip.skeleton.joints[std::size_t(j)];
            if (joint.isEndSite)
                continue;
            const QJsonValue got = bones.value(QString::fromStdString(joint.name));
            if (!got.isArray()) {
                *where = "no bone " + QString::fromStdString(joint.name);
                return 1e30;
            }
            const double d = (vec(got) - place(pose.positions[std::size_t(j)])).norm();
            if (d > worst) {
                worst = d;
                *where = QString("%1 at frame %2").arg(QString::fromStdString(joint.name)).arg(it.key());
            }
        }
    }
    return worst;
}

Clip read(const std::filesystem::path& path)
{
    auto clip = readClip(path);
    if (!clip)
        qFatal("%s", toDisplayString(clip.error()).c_str());
    return *clip;
}

} // namespace

class TestBlenderAddon : public QObject
{
    Q_OBJECT

private slots:
    void initTestCase();
    void installsFromTheZip();
    void badReferenceIsAReportAndAddsNothing();
    void cancelKillsTheCommandLineAndAddsNothing();
    void samplesComeBackAsActionsOnCopies();
    void contentIsExportedAsItPlays();
    void samplesMatchTheCommandLinesFiles();
    void escapeInTheWindowKillsTheCommandLine();

private:
    QProcessEnvironment blenderEnvironment(const std::string& tag) const;
    QJsonObject m_session; // what addon_session.py wrote
    const QJsonObject& m_out = m_session; // read through const operator[] (values, not references)
    std::filesystem::path m_dir, m_work, m_broken;
    Clip m_content;
    QString m_log;
};

void TestBlenderAddon::initTestCase()
{
    const QString blender = QStandardPaths::findExecutable("blender");
    if (blender.isEmpty())
        QSKIP("blender is not on PATH (.ci/install-deps installs it): no add-on check");
    QVERIFY2(std::filesystem::exists(addonZip()), "the add-on's zip is not built (target ms_blender_addon)");
    m_dir = ms::test::outputDir("blender_addon");
    for (const char* sub : { "user-scripts", "user-config", "user-scripts-gui", "user-config-gui", "work", "expected" })
        std::filesystem::remove_all(m_dir / sub);
    m_work = m_dir / "work";
    m_broken = m_dir / "broken-reference.bvh";
    {
        // Truncated inside the hierarchy: OFFSET with two of its three numbers.
        QFile f(QString::fromStdString(m_broken.string()));
        QVERIFY(f.open(QIODevice::WriteOnly));
        f.write("HIERARCHY\nROOT Hips\n{\n\tOFFSET 0 0\n");
    }
    const auto contentPath = ms::test::assimpModels() / "BVH/01_01.bvh";
    m_content = read(contentPath);
    const auto outFile = m_dir / "session.json";
    std::filesystem::remove(outFile);

    QProcess process;
    process.setProcessChannelMode(QProcess::MergedChannels);
    process.setProcessEnvironment(blenderEnvironment(""));
    process.start(blender,
        { "-b", "--factory-startup", "--python-exit-code", "1", "--python", MS_TESTS_SOURCE "/blender/addon_session.py",
            "--", QString::fromStdString(addonZip().string()), MS_CLI, QString::fromStdString(contentPath.string()),
            QString::fromStdString(m_broken.string()), QString::fromStdString(m_work.string()),
            QString::fromStdString(outFile.string()) });
    QVERIFY2(process.waitForStarted(10000), qPrintable(process.errorString()));
    const bool finished = process.waitForFinished(900000);
    m_log = QString::fromUtf8(process.readAll());
    if (!finished)
        process.kill();
    QVERIFY2(finished, "Blender did not finish within 900 s");
    QVERIFY2(process.exitCode() == 0, qPrintable("Blender exited with an error; its output:\n" + m_log));
    QFile f(QString::fromStdString(outFile.string()));
    QVERIFY2(f.open(QIODevice::ReadOnly), qPrintable("Blender wrote no results; its output:\n" + m_log));
    m_session = QJsonDocument::fromJson(f.readAll()).object();
    qInfo("the operator took %.1f s for 2 samples of %d frames", m_out["run"]["seconds"].toDouble(),
        m_content.frameCount);
}

// The add-on goes to user folders of the test's own, never the user's.
QProcessEnvironment TestBlenderAddon::blenderEnvironment(const std::string& tag) const
{
    QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
    env.insert("BLENDER_USER_SCRIPTS", QString::fromStdString((m_dir / ("user-scripts" + tag)).string()));
    env.insert("BLENDER_USER_CONFIG", QString::fromStdString((m_dir / ("user-config" + tag)).string()));
    return env;
}

void TestBlenderAddon::installsFromTheZip()
{
    // Blender imported the module from its user scripts folder, where Install unpacked the zip.
    const QString module = m_out["module"].toString();
    QVERIFY2(module.startsWith(QString::fromStdString((m_dir / "user-scripts").string())), qPrintable(module));
    QVERIFY(module.endsWith("motionstyle_blender/__init__.py"));
    // Blender's own BVH importer (with its defaults) ran with the add-on on: 31 bones, 2,752 frames.
    QCOMPARE(m_out["content"]["bones"].toInt(), m_content.skeleton.jointCountWithoutEndSites());
    QCOMPARE(m_out["content"]["frame_range"].toArray()[1].toDouble(), double(m_content.frameCount));
}

void TestBlenderAddon::badReferenceIsAReportAndAddsNothing()
{
    // An error report reaches a script as bpy.ops' RuntimeError("Error: ..."), with the command
    // line's message: the file, its line, what was expected.
    const QString raised = m_out["broken"]["raised"].toString();
    qInfo("%s", qPrintable(raised));
    QVERIFY2(raised.startsWith("Error: MotionStyle: "), qPrintable(raised));
    // The file ends inside OFFSET's numbers: line 5, column 1, after the last newline.
    QVERIFY2(raised.contains(QString::fromStdString(m_broken.filename().string()) + ":5:1: "), qPrintable(raised));
    QVERIFY2(raised.contains("OFFSET"), qPrintable(raised));
    QVERIFY2(!raised.contains("Traceback"), qPrintable(raised));
    QCOMPARE(m_out["broken"]["after"].toObject(), m_out["before"].toObject());
}

void TestBlenderAddon::cancelKillsTheCommandLineAndAddsNothing()
{
    const QJsonObject cancel = m_out["cancel"].toObject();
    QVERIFY2(cancel["was_running"].toBool(), "the command line had ended before the cancel");
    QCOMPARE(cancel["returncode"].toInt(), -9); // SIGKILL
    QVERIFY(!cancel["alive"].toBool());
    QVERIFY2(!cancel["folder_left"].toBool(), "the temporary folder was left behind");
    QCOMPARE(cancel["after"].toObject(), m_out["before"].toObject());
}

void TestBlenderAddon::samplesComeBackAsActionsOnCopies()
{
    QCOMPARE(names(m_out["run"]["result"]), QString("FINISHED"));
    const QJsonArray added = m_out["new"].toArray();
    QStringList armatures, actions;
    const Eigen::Affine3d original = affine(m_out["content"]["matrix_world"]);
    for (const QJsonValue& v : added) {
        const QJsonObject o = v.toObject();
        if (o["type"].toString() != "ARMATURE")
            continue;
        armatures << o["object"].toString();
        actions << o["action"].toString();
        QCOMPARE(o["bones"].toInt(), m_content.skeleton.jointCountWithoutEndSites());
        QCOMPARE(o["frame_range"].toArray(), m_out["content"]["frame_range"].toArray());
        // Placed beside the original: the same orientation and scale, moved along X.
        const Eigen::Affine3d m = affine(o["matrix_world"]);
        QVERIFY((m.linear() - original.linear()).cwiseAbs().maxCoeff() < 1e-6);
        const Eigen::Vector3d shift = m.translation() - original.translation();
        QVERIFY2(shift.x() > 0 && std::abs(shift.y()) < 1e-9 && std::abs(shift.z()) < 1e-9,
            qPrintable(QString("shift %1 %2 %3").arg(shift.x()).arg(shift.y()).arg(shift.z())));
    }
    QCOMPARE(added.size(), 2); // two armatures, nothing else
    armatures.sort();
    actions.sort();
    QCOMPARE(actions, QStringList({ "01_01 · elderly · seed 1", "01_01 · elderly · seed 2" }));
    QCOMPARE(armatures, actions); // each copy (object and armature data) is named after its action
    // The scene keeps its rate, range and frame (the importer changes them).
    const QJsonObject after = m_out["run"]["after"].toObject();
    for (const char* key : { "fps", "range", "frame" })
        QCOMPARE(after[key], m_out["before"][key]);
    QCOMPARE(after["actions"].toArray().size(), m_out["before"]["actions"].toArray().size() + 2);
    QCOMPARE(after["armatures"].toArray().size(), m_out["before"]["armatures"].toArray().size() + 2);
    for (const QString& name : actions)
        QVERIFY2(after["armatures"].toArray().contains(name), qPrintable(name));
}

void TestBlenderAddon::contentIsExportedAsItPlays()
{
    // The clip the add-on handed to motionstyle (Blender's exporter, then Y up) is 01_01 itself, and
    // the original armature in Blender plays it.
    const Clip exported = read(m_work / "content.bvh");
    QCOMPARE(exported.frameCount, m_content.frameCount);
    QCOMPARE(exported.skeleton.jointCountWithoutEndSites(), m_content.skeleton.jointCountWithoutEndSites());
    const double height = skeletonHeight(m_content.skeleton);
    const QJsonObject blender = m_out["positions"][m_out["content"]["object"].toString()].toObject();
    QString where;
    const double vsBlender = worstDistance(exported, blender, 1, toBlender, &where);
    qInfo("exported clip against the armature in Blender: %.3g (%.3g of the height, %s)", vsBlender, vsBlender / height,
        qPrintable(where));
    QVERIFY(vsBlender <= 1e-4 * height);
    const double vsSource = worstDistance(m_content, blender, 1, toBlender, &where);
    qInfo("01_01.bvh against the armature in Blender: %.3g (%s)", vsSource, qPrintable(where));
    QVERIFY(vsSource <= 1e-4 * height);
}

void TestBlenderAddon::samplesMatchTheCommandLinesFiles()
{
    // motionstyle stylize, run here on the clip the add-on exported, with the same style and seeds.
    const auto expectedDir = m_dir / "expected";
    const auto run = ms::test::runProcess(MS_CLI,
        { "stylize", QString::fromStdString((m_work / "content.bvh").string()), "--label", "elderly", "--samples", "2",
            "--seed", "1", "-o", QString::fromStdString(expectedDir.string()) },
        300000);
    QVERIFY2(run.exitCode == 0, run.err.constData());
    const Eigen::Affine3d original = affine(m_out["content"]["matrix_world"]);
    const double height = skeletonHeight(m_content.skeleton);
    double apart = 0;
    for (int seed : { 1, 2 }) {
        const auto file = expectedDir / ("content_label-elderly_s" + std::to_string(seed) + ".bvh");
        QVERIFY2(std::filesystem::exists(file), file.c_str());
        const Clip sample = read(file);
        const QString name = QString("01_01 · elderly · seed %1").arg(seed);
        QJsonObject placed;
        for (const QJsonValue& v : m_out["new"].toArray())
            if (v["object"].toString() == name)
                placed = v.toObject();
        QVERIFY(!placed.isEmpty());
        const Eigen::Affine3d copy = affine(placed["matrix_world"]);
        const auto place = [&](const Eigen::Vector3d& p) { return copy * (original.inverse() * toBlender(p)); };
        QString where;
        const double worst = worstDistance(sample, m_out["positions"][name].toObject(), 1, place, &where);
        qInfo("seed %d: worst joint distance %.3g, %.3g of the height %.3g (%s)", seed, worst, worst / height, height,
            qPrintable(where));
        QVERIFY2(worst <= 1e-4 * height, qPrintable(where));
        // Not the content moved over: the sample differs from it (the elderly pose, then per seed).
        apart = std::max(apart, worstDistance(m_content, m_out["positions"][name].toObject(), 1, place, &where));
    }
    qInfo("samples against the content: up to %.3g", apart);
    QVERIFY(apart > 0.05 * height);
}

// In Blender's window (Xvfb under ctest): the operator started as the sidebar's button starts it
// returns at once while the command line runs and the event loop goes on; Esc kills the child.
void TestBlenderAddon::escapeInTheWindowKillsTheCommandLine()
{
    if (qEnvironmentVariableIsEmpty("DISPLAY"))
        QSKIP("no X display (run ctest under .ci/with-xvfb): the Esc key is checked in Blender's window");
    const auto outFile = m_dir / "gui-session.json";
    std::filesystem::remove(outFile);
    QProcess process;
    process.setProcessChannelMode(QProcess::MergedChannels);
    process.setProcessEnvironment(blenderEnvironment("-gui"));
    process.start(QStandardPaths::findExecutable("blender"),
        { "--factory-startup", "--enable-event-simulate", "--python", MS_TESTS_SOURCE "/blender/addon_gui_session.py",
            "--", QString::fromStdString(addonZip().string()), MS_CLI,
            QString::fromStdString((ms::test::assimpModels() / "BVH/01_01.bvh").string()),
            QString::fromStdString(outFile.string()) });
    QVERIFY2(process.waitForStarted(10000), qPrintable(process.errorString()));
    const bool finished = process.waitForFinished(900000);
    const QString log = QString::fromUtf8(process.readAll());
    if (!finished)
        process.kill();
    QVERIFY2(finished, "Blender did not finish within 900 s");
    QFile f(QString::fromStdString(outFile.string()));
    QVERIFY2(f.open(QIODevice::ReadOnly), qPrintable("Blender wrote no results; its output:\n" + log));
    const QJsonObject gui = QJsonDocument::fromJson(f.readAll()).object();
    QVERIFY2(!gui.contains("error"), qPrintable(gui["error"].toString()));
    QCOMPARE(names(gui["invoke"]["result"]), QString("RUNNING_MODAL"));
    QCOMPARE(gui["invoke"]["jobs"].toInt(), 1);
    QCOMPARE(gui["running_before_escape"].toArray(), QJsonArray({ true }));
    QVERIFY2(gui["ticks_before_escape"].toInt() >= gui["ticks_at_invoke"].toInt() + 3,
        "Blender's event loop stood still while the command line ran");
    QVERIFY(!gui["alive_after_escape"].toBool());
    QCOMPARE(gui["jobs_after_escape"].toInt(), 0);
    QCOMPARE(gui["after"].toObject(), gui["before"].toObject());
    QVERIFY2(!log.contains("Traceback"), qPrintable(log));
}

QTEST_GUILESS_MAIN(TestBlenderAddon)
#include "tst_blender_addon.moc"
