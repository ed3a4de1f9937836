// Blender 3.4 (Debian's `blender`, headless) as a second reader of what we export: BVH, glTF, GLB and
// binary FBX of a real clip (CMU 01_01, cropped) and of a generated one (odd channel layouts, derived
// from transforms as stylized results are). blender_import.py imports each file with Blender's own
// importer and reports its armatures, bones, action frame range, frame rate and every bone's world
// position at one frame; these are checked against the clip (joint counts) and our own forward
// kinematics, mapped into Blender's space: BVH imported without axis change, glTF Y up -> Blender Z up
// ((x, y, z) -> (x, -z, y), metres as is), FBX the same turn and the file's unit (UnitScaleFactor, as our
// importer reads it back) to metres. One Blender run imports every file (it takes ~1.5 s to start).
// Skipped where `blender` is not installed.

#include "io/clip_file.h"
#include "io/kinematics.h"
#include "test_utils.h"

#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QObject>
#include <QProcess>
#include <QStandardPaths>
#include <QTest>

#include <map>
#include <string>
#include <vector>

using namespace ms;
using namespace ms::io;

namespace {

// Frames [first, first + count) of a clip, keeping its channel values (so BVH stays exact).
Clip crop(const Clip& clip, int first, int count)
{
    Clip out;
    out.skeleton = clip.skeleton;
    out.frameTime = clip.frameTime;
    out.sourcePath = clip.sourcePath;
    out.resetTransforms(count);
    const int J = clip.skeleton.size();
    for (int f = 0; f < count; ++f)
        for (int j = 0; j < J; ++j) {
            out.translation(f, j) = clip.translation(first + f, j);
            out.rotation(f, j) = clip.rotation(first + f, j);
        }
    if (clip.sourceChannels.rows() == clip.frameCount)
        out.sourceChannels = clip.sourceChannels.middleRows(first, count);
    return out;
}

Joint joint(const char* name, int parent, Eigen::Vector3d offset, std::vector<Channel> channels)
{
    Joint j;
    j.name = name;
    j.parent = parent;
    j.offset = offset;
    j.channels = std::move(channels);
    j.isEndSite = j.channels.empty() && std::string(name).rfind("End", 0) == 0;
    return j;
}

// A small rig in centimetres with the channel layouts Blender's BVH importer cannot read as they are
// (1 and 2 channels, none, position and one rotation) and several Euler orders, moving in every joint,
// 40 frames at 30 fps, without source channels (as a stylized result is).
Clip generatedClip()
{
    using C = Channel;
    Clip clip;
    clip.skeleton.joints = {
        joint("Hips", -1, { 0, 95, 0 },
            { C::Xposition, C::Yposition, C::Zposition, C::Yrotation, C::Xrotation, C::Zrotation }),
        joint("Spine", 0, { 0, 12, 1 }, { C::Zrotation, C::Yrotation, C::Xrotation }),
        joint("Neck", 1, { 0, 40, -2 }, { C::Xrotation, C::Zrotation }),
        joint("EndHead", 2, { 0, 18, 0 }, {}),
        joint("LeftArm", 1, { 18, 35, 0 }, { C::Zrotation }),
        joint("EndLeftHand", 4, { 28, 0, 0 }, {}),
        joint("RightArm", 1, { -18, 35, 0 }, { C::Yposition, C::Xrotation }),
        joint("EndRightHand", 6, { -28, 0, 0 }, {}),
        joint("LeftUpLeg", 0, { 9, -5, 0 }, {}),
        joint("LeftFoot", 8, { 0, -85, 3 }, { C::Xrotation, C::Yrotation, C::Zrotation }),
        joint("EndLeftToe", 9, { 0, -5, 12 }, {}),
        joint("RightUpLeg", 0, { -9, -5, 0 }, { C::Zrotation, C::Xrotation, C::Yrotation }),
        joint("EndRightFoot", 11, { 0, -90, 10 }, {}),
    };
    clip.frameTime = 1.0 / 30.0;
    const int frames = 40;
    clip.resetTransforms(frames);
    std::vector<double> row(std::size_t(clip.skeleton.channelCount()));
    for (int f = 0; f < frames; ++f) {
        const double t = f / 30.0;
        for (std::size_t k = 0; k < row.size(); ++k)
            row[k] = (k < 3 ? 10.0 : 35.0) * std::sin(1.7 * t + 0.9 * double(k)) + (k == 1 ? 95.0 : 0.0);
        applyChannelRow(clip, f, row.data());
    }
    clip.sourcePath = "generated.bvh";
    return clip;
}

// The node name our exporters give a joint: its own, or "EndSite_<parent>" for an unnamed end site.
std::string exportedName(const Skeleton& sk, int j)
{
    const Joint& joint = sk.joints[std::size_t(j)];
    return joint.name.empty() && joint.isEndSite ? "EndSite_" + sk.joints[std::size_t(joint.parent)].name : joint.name;
}

struct Export {
    std::string clipName, format;
    std::filesystem::path file;
    const Clip* clip = nullptr;
    int frame = 0; // our frame whose pose is compared
};

} // namespace

class TestBlenderInterop : public QObject
{
    Q_OBJECT

private slots:
    void initTestCase();
    void blenderReadsOurExports_data();
    void blenderReadsOurExports();

private:
    Clip m_cmu, m_generated;
    std::vector<Export> m_exports;
    std::map<std::string, QJsonObject> m_results; // by file
    QString m_blenderLog;
};

void TestBlenderInterop::initTestCase()
{
    const QString blender = QStandardPaths::findExecutable("blender");
    if (blender.isEmpty())
        QSKIP("blender is not on PATH (.ci/install-deps installs it): no Blender interop check");
    const QString script = QStringLiteral(MS_TESTS_SOURCE "/io/blender_import.py");
    QVERIFY2(QFile::exists(script), qPrintable(script));

    auto read = readClip(ms::test::assimpModels() / "BVH/01_01.bvh");
    QVERIFY2(read, read ? "" : toDisplayString(read.error()).c_str());
    m_cmu = crop(*read, 600, 48); // 0.4 s of the walk at 120 fps
    m_generated = generatedClip();

    const auto dir = ms::test::outputDir("blender_interop");
    QJsonArray jobs;
    for (const auto& [name, clip] :
        { std::pair<std::string, const Clip*> { "cmu", &m_cmu }, { "generated", &m_generated } })
        for (const char* format : { "bvh", "gltf", "glb", "fbx" }) {
            Export e { name, format, dir / (name + "." + format), clip, clip->frameCount * 2 / 3 };
            const Status written = writeClip(*clip, e.file);
            QVERIFY2(written, written ? "" : toDisplayString(written.error()).c_str());
            // Blender's BVH and FBX importers start at frame 1; glTF at 0 (the scene is set to the clip's
            // rate, so frames are ours).
            const int blenderFrame = e.frame + (e.format == "bvh" || e.format == "fbx" ? 1 : 0);
            jobs.append(QJsonObject { { "file", QString::fromStdString(e.file.string()) }, { "frame", blenderFrame },
                { "fps", clip->fps() } });
            m_exports.push_back(std::move(e));
        }
    const auto jobsFile = dir / "jobs.json";
    const auto resultsFile = dir / "results.json";
    std::filesystem::remove(resultsFile);
    {
        QFile f(QString::fromStdString(jobsFile.string()));
        QVERIFY(f.open(QIODevice::WriteOnly));
        f.write(QJsonDocument(jobs).toJson());
    }
    QProcess process;
    process.setProcessChannelMode(QProcess::MergedChannels);
    process.start(blender,
        { "-b", "--factory-startup", "--python-exit-code", "1", "--python", script, "--",
            QString::fromStdString(jobsFile.string()), QString::fromStdString(resultsFile.string()) });
    QVERIFY2(process.waitForStarted(10000), qPrintable(process.errorString()));
    const bool finished = process.waitForFinished(120000);
    m_blenderLog = QString::fromUtf8(process.readAll());
    if (!finished)
        process.kill();
    QVERIFY2(finished, "Blender did not finish within 120 s");
    QFile f(QString::fromStdString(resultsFile.string()));
    QVERIFY2(f.open(QIODevice::ReadOnly), qPrintable("Blender wrote no results; its output:\n" + m_blenderLog));
    const QJsonArray results = QJsonDocument::fromJson(f.readAll()).array();
    for (const QJsonValue& v : results)
        m_results[v.toObject().value("file").toString().toStdString()] = v.toObject();
    // Exit status 1 (--python-exit-code) when an import failed; each failure is reported below by file.
    if (process.exitCode() != 0)
        qWarning("Blender exited with %d", process.exitCode());
}

void TestBlenderInterop::blenderReadsOurExports_data()
{
    QTest::addColumn<int>("index");
    for (std::size_t i = 0; i < m_exports.size(); ++i)
        QTest::addRow("%s %s", m_exports[i].clipName.c_str(), m_exports[i].format.c_str()) << int(i);
}

void TestBlenderInterop::blenderReadsOurExports()
{
    QFETCH(int, index);
    const Export& e = m_exports[std::size_t(index)];
    const Clip& clip = *e.clip;
    const Skeleton& sk = clip.skeleton;
    const auto found = m_results.find(e.file.string());
    QVERIFY2(
        found != m_results.end(), qPrintable("Blender reported nothing for the file; its output:\n" + m_blenderLog));
    const QJsonObject& r = found->second;
    QVERIFY2(!r.contains("error"), qPrintable("Blender failed: " + r.value("error").toString() + "\n" + m_blenderLog));

    // One armature. Bones: BVH and glTF make one per joint (an end site is a bone's tip, or a leaf node
    // outside the skin); our FBX has every joint, end sites included, as a LimbNode.
    QCOMPARE(r.value("armatures").toInt(), 1);
    const int bones = e.format == "fbx" ? sk.size() : sk.jointCountWithoutEndSites();
    QCOMPARE(r.value("bones").toInt(), bones);

    // The action covers every frame once, at the clip's rate.
    const double first = e.format == "bvh" || e.format == "fbx" ? 1.0 : 0.0;
    const QJsonArray range = r.value("frame_range").toArray();
    QCOMPARE(range.size(), 2);
    qInfo("frames %g-%g, %.4f fps (clip: %d frames, %.4f fps)", range[0].toDouble(), range[1].toDouble(),
        r.value("fps").toDouble(), clip.frameCount, clip.fps());
    QVERIFY(std::abs(range[0].toDouble() - first) < 1e-3);
    QVERIFY(std::abs(range[1].toDouble() - (first + clip.frameCount - 1)) < 1e-3);
    QVERIFY(std::abs(r.value("fps").toDouble() - clip.fps()) < 1e-4 * clip.fps());

    // Every joint's world position at one frame against our forward kinematics in Blender's space.
    double metres = 1.0; // Blender metres per file unit
    if (e.format == "fbx") {
        const auto back = readClip(e.file);
        QVERIFY2(back, back ? "" : toDisplayString(back.error()).c_str());
        metres = back->declaredMetresPerUnit;
        QVERIFY(metres > 0);
    }
    const auto toBlender = [&](const Eigen::Vector3d& p) {
        if (e.format == "bvh")
            return p; // imported with axis_forward='Y', axis_up='Z': no change
        return Eigen::Vector3d(metres * p.x(), -metres * p.z(), metres * p.y());
    };
    const GlobalPose pose = forwardKinematics(clip, e.frame);
    const QJsonObject positions = r.value("positions").toObject();
    double worst = 0, height = 0;
    std::string worstJoint;
    for (int j = 0; j < sk.size(); ++j) {
        const Eigen::Vector3d expected = toBlender(pose.positions[std::size_t(j)]);
        height = std::max(height, expected.norm());
        if (sk.joints[j].isEndSite && e.format != "fbx")
            continue;
        const QJsonArray p = positions.value(QString::fromStdString(exportedName(sk, j))).toArray();
        QVERIFY2(p.size() == 3, ("no bone " + exportedName(sk, j)).c_str());
        const Eigen::Vector3d got(p[0].toDouble(), p[1].toDouble(), p[2].toDouble());
        const double error = (got - expected).cwiseAbs().maxCoeff();
        if (error > worst) {
            worst = error;
            worstJoint = exportedName(sk, j);
        }
    }
    // Blender stores floats. Measured: BVH and FBX at most 1.2e-7 of the figure's extent (CMU FBX 2.6e-7 m,
    // generated BVH 8.2e-6 cm), glTF 1.5e-6 (its importer rebuilds the pose from the skin's inverse bind
    // matrices, and keys of the 120.0005 fps CMU clip fall 2e-4 frames off Blender's 120 fps grid).
    const double tolerance = e.format == "gltf" || e.format == "glb" ? 5e-6 : 1e-6;
    qInfo("frame %d: worst joint position error %.3g (%s), %.3g of the figure's extent %.3g", e.frame, worst,
        worstJoint.c_str(), worst / height, height);
    QVERIFY2(worst <= tolerance * height, qPrintable(QString::number(worst)));
}

QTEST_GUILESS_MAIN(TestBlenderInterop)
#include "tst_blender_interop.moc"
