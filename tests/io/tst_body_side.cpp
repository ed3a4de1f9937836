// The one left/right naming rule (io/body_side.h): the names it gives every joint of the BVH files at
// hand, and of the rigs' naming schemes, are those the mirroring code gave before the rule moved
// (the earlier function is kept here verbatim as the reference), so mirroring results do not change.

#include "io/body_side.h"
#include "io/clip_file.h"
#include "io/kinematics.h"
#include "test_utils.h"

#include <QTest>

#include <cctype>
#include <filesystem>
#include <string_view>

namespace {

// io/kinematics.cpp's swapSide() as it was before the rule moved to io/body_side.cpp.
// The name with its side marker swapped, or empty when it has none. Works on the original spelling
// so that the partner is found by exact name.
std::string oldSwapSide(const std::string& name)
{
    struct Pattern {
        std::string_view a, b;
    };
    // Whole words first, then single-letter markers at the start or end, with a separator.
    static const Pattern words[] = { { "Left", "Right" }, { "left", "right" }, { "LEFT", "RIGHT" } };
    for (const auto& [a, b] : words) {
        if (auto pos = name.find(a); pos != std::string::npos)
            return name.substr(0, pos) + std::string(b) + name.substr(pos + a.size());
        if (auto pos = name.find(b); pos != std::string::npos)
            return name.substr(0, pos) + std::string(a) + name.substr(pos + b.size());
    }
    // A lone L/R between separators ("Bip01 L Thigh", "Shoulder_L", "thigh.L"), or a leading L/R
    // before a capital ("LHipJoint").
    static const std::string_view seps = "_.: -";
    auto isSep = [](char c) { return seps.find(c) != std::string_view::npos; };
    const std::size_t n = name.size();
    for (std::size_t i = 0; i < n && n >= 2; ++i) {
        const char c = name[i];
        const char swapped = c == 'L' ? 'R' : c == 'R' ? 'L' : c == 'l' ? 'r' : c == 'r' ? 'l' : 0;
        if (!swapped)
            continue;
        const bool startsWord = i == 0 || isSep(name[i - 1]);
        const bool endsWord = i + 1 == n || isSep(name[i + 1])
            || (i == 0 && (c == 'L' || c == 'R') && std::isupper(static_cast<unsigned char>(name[1])));
        if (startsWord && endsWord) {
            std::string out = name;
            out[i] = swapped;
            return out;
        }
    }
    return {};
}

} // namespace

class TestBodySide : public QObject
{
    Q_OBJECT

private slots:
    void namingSchemes_data();
    void namingSchemes();
    void sameAsBeforeOnEveryFileAtHand();
};

void TestBodySide::namingSchemes_data()
{
    QTest::addColumn<QString>("name");
    QTest::addColumn<int>("side");
    QTest::addColumn<QString>("partner");
    const int L = int(ms::io::NameSide::Left), R = int(ms::io::NameSide::Right), N = int(ms::io::NameSide::None);
    QTest::newRow("CMU") << "LeftUpLeg" << L << "RightUpLeg";
    QTest::newRow("CMU hip") << "RHipJoint" << R << "LHipJoint";
    QTest::newRow("Bandai") << "UpperLeg_L" << L << "UpperLeg_R";
    QTest::newRow("Biped") << "Bip01 R Thigh" << R << "Bip01 L Thigh";
    QTest::newRow("Blender") << "thigh.l" << L << "thigh.r";
    QTest::newRow("lower word") << "hand_right" << R << "hand_left";
    QTest::newRow("upper word") << "LEFTFOOT" << L << "RIGHTFOOT";
    QTest::newRow("centre") << "Spine1" << N << "";
    QTest::newRow("not a marker") << "Lhand" << N << "";
    QTest::newRow("one letter") << "L" << N << "";
}

void TestBodySide::namingSchemes()
{
    QFETCH(QString, name);
    QFETCH(int, side);
    QFETCH(QString, partner);
    const std::string n = name.toStdString();
    QCOMPARE(int(ms::io::sideOfName(n)), side);
    QCOMPARE(QString::fromStdString(ms::io::swapSideName(n)), partner);
    QCOMPARE(ms::io::swapSideName(n), oldSwapSide(n));
}

void TestBodySide::sameAsBeforeOnEveryFileAtHand()
{
    std::vector<std::filesystem::path> files;
    for (const auto& dir : { ms::test::assimpModels() / "BVH" }) {
        if (!std::filesystem::exists(dir))
            continue;
        for (const auto& e : std::filesystem::recursive_directory_iterator(dir))
            if (e.path().extension() == ".bvh" && files.size() < 40)
                files.push_back(e.path());
    }
    if (files.empty())
        QSKIP("no BVH files at hand");
    int names = 0;
    for (const auto& f : files) {
        auto clip = ms::io::readClip(f);
        if (!clip)
            continue;
        for (const ms::io::Joint& j : clip->skeleton.joints) {
            QCOMPARE(ms::io::swapSideName(j.name), oldSwapSide(j.name));
            ++names;
        }
    }
    QVERIFY(names > 50);
}

QTEST_APPLESS_MAIN(TestBodySide)
#include "tst_body_side.moc"
