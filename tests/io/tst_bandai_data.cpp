// Every Bandai-Namco clip in ../shared/data: 22 joints at 30 fps, and a BVH round trip that changes no
// channel by more than 1e-4 (it is exact). Label `data`: registered only where the folder exists.

#include "io/bvh.h"
#include "io/kinematics.h"
#include "test_utils.h"

#include <QTest>

#include <algorithm>
#include <filesystem>

using namespace ms::io;

class TestBandaiData : public QObject
{
    Q_OBJECT
private slots:
    void everyClipReadsAndRoundTrips();
    void mirroringABandaiClipKeepsItsSkeleton();
};

void TestBandaiData::everyClipReadsAndRoundTrips()
{
    std::vector<std::filesystem::path> files;
    for (const auto& entry : std::filesystem::recursive_directory_iterator(ms::test::sharedData() / "bandai-namco"))
        if (entry.path().extension() == ".bvh")
            files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    QVERIFY2(files.size() > 100, "expected the Bandai-Namco clips under ../shared/data/bandai-namco");

    double worst = 0;
    int minFrames = 1 << 30, maxFrames = 0;
    for (const auto& file : files) {
        const auto clip = readBvh(file);
        QVERIFY2(clip.ok(), clip.ok() ? "" : ms::toDisplayString(clip.error()).c_str());
        QCOMPARE(clip->skeleton.jointCountWithoutEndSites(), 22);
        QCOMPARE(clip->skeleton.joints[0].name, std::string("joint_Root"));
        QVERIFY(std::abs(clip->fps() - 30.0) < 0.01);
        QCOMPARE(ms::test::name(guessUnit(standingHeight(*clip))), ms::test::name(LengthUnit::Centimetre));
        const auto back = parseBvh(formatBvh(*clip), file);
        QVERIFY(back.ok());
        QCOMPARE(back->frameCount, clip->frameCount);
        worst = std::max(worst, (back->sourceChannels - clip->sourceChannels).cwiseAbs().maxCoeff());
        minFrames = std::min(minFrames, clip->frameCount);
        maxFrames = std::max(maxFrames, clip->frameCount);
    }
    qInfo("%zu clips, %d to %d frames, worst round-trip channel difference %g", files.size(), minFrames, maxFrames,
        worst);
    QVERIFY(worst <= 1e-4);
}

void TestBandaiData::mirroringABandaiClipKeepsItsSkeleton()
{
    std::filesystem::path file;
    for (const auto& entry :
        std::filesystem::directory_iterator(ms::test::sharedData() / "bandai-namco/dataset-2/data"))
        if (entry.path().extension() == ".bvh"
            && entry.path().filename().string().find("_walk_") != std::string::npos) {
            file = entry.path();
            break;
        }
    QVERIFY(!file.empty());
    const auto clip = readBvh(file);
    QVERIFY(clip.ok());
    // Bandai's joint frames are bone-aligned, so no single local axis mirrors every left offset onto
    // its right one; X fits best, and mirroring still reflects the world pose exactly.
    QCOMPARE(ms::test::name(mirrorAxis(clip->skeleton)), ms::test::name(Axis::X));
    const Clip mirrored = mirror(*clip);
    const auto pairs = mirrorPairs(clip->skeleton);
    const int handL = clip->skeleton.find("Hand_L"), handR = clip->skeleton.find("Hand_R");
    QCOMPARE(pairs[handL], handR);
    for (int f = 0; f < clip->frameCount; f += 10) {
        const GlobalPose a = forwardKinematics(*clip, f), b = forwardKinematics(mirrored, f);
        for (int j = 0; j < clip->skeleton.size(); ++j) {
            if (clip->skeleton.joints[j].isEndSite)
                continue;
            Eigen::Vector3d want = a.positions[pairs[j]];
            want.x() = -want.x();
            QVERIFY2(
                ms::test::near(b.positions[j], want, 1e-9), qPrintable(QString("frame %1 joint %2").arg(f).arg(j)));
        }
    }
}

QTEST_APPLESS_MAIN(TestBandaiData)
#include "tst_bandai_data.moc"
