// The BVH reader: malformed files first (every one gets file:line:col and no crash), then every edge
// case of the BVH edge-case list in io/bvh.h on generated files, then the real CMU and Boxing files.

#include "io/bvh.h"
#include "io/kinematics.h"
#include "test_utils.h"

#include <QTest>

#include <clocale>
#include <fstream>
#include <locale>
#include <sstream>

using namespace ms::io;

namespace {

// A small valid file; the line numbers in the malformed cases refer to it:
//  1 HIERARCHY / 2 ROOT / 3 { / 4 OFFSET / 5 CHANNELS / 6 JOINT / 7 { / 8 OFFSET / 9 CHANNELS /
// 10 End Site / 11 { / 12 OFFSET / 13 } / 14 } / 15 } / 16 MOTION / 17 Frames / 18 Frame Time /
// 19-20 frames.
const QStringList kBaseLines = {
    "HIERARCHY",
    "ROOT Hips",
    "{",
    "\tOFFSET 0 0 0",
    "\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation",
    "\tJOINT Spine",
    "\t{",
    "\t\tOFFSET 0 10 0",
    "\t\tCHANNELS 3 Zrotation Xrotation Yrotation",
    "\t\tEnd Site",
    "\t\t{",
    "\t\t\tOFFSET 0 5 0",
    "\t\t}",
    "\t}",
    "}",
    "MOTION",
    "Frames: 2",
    "Frame Time: 0.0333333",
    "0 90 0 0 0 0 10 20 30",
    "1 90 0 5 0 0 15 25 35",
};

QByteArray joined(const QStringList& lines, const char* eol = "\n")
{
    return (lines.join(eol) + eol).toUtf8();
}
QByteArray base()
{
    return joined(kBaseLines);
}

// The base file with 1-based line n replaced (an empty replacement keeps an empty line).
QByteArray withLine(int n, const QString& replacement)
{
    QStringList lines = kBaseLines;
    lines[n - 1] = replacement;
    return joined(lines);
}

QByteArray withoutLine(int n)
{
    QStringList lines = kBaseLines;
    lines.removeAt(n - 1);
    return joined(lines);
}

// The first n lines only.
QByteArray truncatedAfter(int n)
{
    return joined(kBaseLines.mid(0, n));
}

Clip parseOrFail(const QByteArray& text, const char* name = "test.bvh")
{
    auto clip = parseBvh(std::string_view(text.constData(), std::size_t(text.size())), name);
    if (!clip)
        qFatal("unexpected parse failure: %s", ms::toDisplayString(clip.error()).c_str());
    return std::move(*clip);
}

QByteArray deepHierarchy(int depth)
{
    QByteArray text = "HIERARCHY\nROOT j0\n{\nOFFSET 0 0 0\nCHANNELS 3 Zrotation Xrotation Yrotation\n";
    for (int i = 1; i < depth; ++i)
        text += "JOINT j" + QByteArray::number(i) + "\n{\nOFFSET 0 1 0\n";
    for (int i = 1; i < depth; ++i)
        text += "}\n";
    text += "}\nMOTION\nFrames: 1\nFrame Time: 0.1\n0 0 0\n";
    return text;
}

} // namespace

class TestBvhReader : public QObject
{
    Q_OBJECT
private slots:
    void rejectsMalformed_data();
    void rejectsMalformed();
    void missingFileNamesTheFile();
    void readsTheBaseFile();
    void honoursEachJointsRotationOrder();
    void channelsInAnyOrderAndCount();
    void acceptsNamedEndSitesAndBracesOnTheNameLine();
    void readsSeveralRoots();
    void keepsNamesWithSpacesColonsAndDots();
    void writerKeepsNamesReadable();
    void lineEndsDoNotMatter_data();
    void lineEndsDoNotMatter();
    void acceptsBomLowerCaseKeywordsAndNumberForms();
    void frameTimeZeroIsAssumedWithAWarning();
    void framesZeroIsASkeleton();
    void surplusFramesAreKeptWithAWarning();
    void veryLongLines();
    void unaffectedByACommaDecimalLocale();
    void readsCmuClip();
    void readsBoxingClip();
    void wideSkeletonAndDuplicateNames();
    void readingFilesInTurnMatchesParsingTheirBytes();
};

void TestBvhReader::rejectsMalformed_data()
{
    QTest::addColumn<QByteArray>("text");
    QTest::addColumn<QString>("messagePart");
    QTest::addColumn<int>("line");

    QTest::addRow("empty file") << QByteArray() << "expected 'HIERARCHY', found end of file" << 1;
    QTest::addRow("binary garbage") << QByteArray("\x7f"
                                                  "ELF\x01\x02\x00\x00",
        8) << "expected 'HIERARCHY'" << 1;
    QTest::addRow("hierarchy only") << QByteArray("HIERARCHY\n") << "expected 'ROOT'" << 2;
    QTest::addRow("truncated in a joint") << truncatedAfter(8) << "expected '}' closing joint 'Spine'" << 9;
    QTest::addRow("truncated before motion") << truncatedAfter(15) << "expected 'ROOT' or 'MOTION'" << 16;
    QTest::addRow("truncated after Frames") << truncatedAfter(17) << "expected 'Frame Time:'" << 18;
    QTest::addRow("truncated mid frame") << base().left(base().size() - 10) << "has 6 values, expected 9" << 20;
    QTest::addRow("missing MOTION") << withoutLine(16) << "expected 'ROOT' or 'MOTION', found 'Frames:'" << 16;
    QTest::addRow("unknown keyword") << withLine(8, "\t\tSCALE 1 1 1") << "found 'SCALE'" << 8;
    QTest::addRow("no joint name") << withLine(6, "\tJOINT") << "expected a joint name" << 6;
    QTest::addRow("no OFFSET") << withLine(8, "") << "joint 'Spine' has no OFFSET" << 14;
    QTest::addRow("second OFFSET") << withLine(9, "\t\tOFFSET 1 2 3") << "second OFFSET" << 9;
    QTest::addRow("short OFFSET") << withLine(4, "\tOFFSET 0 0") << "expected an OFFSET value, found 'CHANNELS'" << 5;
    QTest::addRow("inf in OFFSET") << withLine(4, "\tOFFSET 0 inf 0")
                                   << "expected an OFFSET value (a finite number), found 'inf'" << 4;
    QTest::addRow("seven channels") << withLine(
        5, "\tCHANNELS 7 Xposition Yposition Zposition Zrotation Xrotation Yrotation Xrotation")
                                    << "expected at most 6 channels, found 7" << 5;
    QTest::addRow("absurd channel count")
        << withLine(5, "\tCHANNELS 99999999999 Xposition") << "expected a channel count, found '99999999999'" << 5;
    QTest::addRow("unknown channel") << withLine(9, "\t\tCHANNELS 3 Zrotation Xrotation Wrotation")
                                     << "expected a channel name (Xposition ... Zrotation), found 'Wrotation'" << 9;
    QTest::addRow("repeated position channel")
        << withLine(5, "\tCHANNELS 3 Xposition Xposition Zposition") << "channel Xposition listed twice" << 5;
    QTest::addRow("End without Site") << withLine(10, "\t\tEnd") << "expected 'Site' after 'End'" << 11;
    QTest::addRow("negative frame count") << withLine(17, "Frames: -1") << "expected a frame count, found '-1'" << 17;
    QTest::addRow("Frames without number") << withLine(17, "Frames:") << "expected a frame count, found 'Frame'" << 18;
    QTest::addRow("Frame Time missing") << withLine(18, "Frame 0.03") << "expected 'Time:' after 'Frame'" << 18;
    QTest::addRow("frame time not a number")
        << withLine(18, "Frame Time: fast") << "expected a frame time in seconds, found 'fast'" << 18;
    QTest::addRow("too few values") << withLine(20, "1 90 0 5 0 0 15 25")
                                    << "frame 2 (line 20) has 8 values, expected 9" << 20;
    QTest::addRow("too many values") << withLine(19, "0 90 0 0 0 0 10 20 30 7")
                                     << "frame 1 has more than 9 values, expected 9; found '7'" << 19;
    QTest::addRow("NaN value") << withLine(19, "0 90 nan 0 0 0 10 20 30")
                               << "expected a channel value (a finite number), found 'nan'" << 19;
    QTest::addRow("infinite value") << withLine(19, "0 90 -inf 0 0 0 10 20 30") << "found '-inf'" << 19;
    QTest::addRow("out of range value") << withLine(19, "0 90 1e999 0 0 0 10 20 30") << "(out of range)" << 19;
    // Finite values that no motion holds: a root 1e39 units away overflowed the stylizer's floats into
    // nan, one at 1e300 its squares; the limit is 1e8 (1,000 km in centimetres, 280,000 turns).
    QTest::addRow("value past the limit")
        << withLine(19, "0 90 1e39 0 0 0 10 20 30") << "found 1e39, beyond +-1e8: no motion holds that" << 19;
    QTest::addRow("negative value past the limit")
        << withLine(20, "1 90 0 5 0 0 15 25 -1e300") << "found -1e300, beyond +-1e8" << 20;
    QTest::addRow("OFFSET past the limit") << withLine(4, "\tOFFSET 0 2e8 0") << "found 2e8, beyond +-1e8" << 4;
    // A Frame Time that no recording has: 1e-300 s made the rate 1e300 fps.
    QTest::addRow("Frame Time far too short")
        << withLine(18, "Frame Time: 1e-300") << "Frame Time 1e-300 s is shorter than 0.0001 s (over 10,000 fps)" << 18;
    QTest::addRow("hex value") << withLine(19, "0 90 0x5 0 0 0 10 20 30") << "expected a channel value, found '0x5'"
                               << 19;
    QTest::addRow("comma decimal") << withLine(19, "0 90,5 0 0 0 0 10 20 30") << "found '90,5'" << 19;
    QTest::addRow("fewer frames than declared")
        << withLine(17, "Frames: 3") << "file ends after 2 frames, expected 3 (Frames: on line 17)" << 21;
    QTest::addRow("absurd frame count") << withLine(17, "Frames: 99999999999999")
                                        << "frame count 99999999999999 x 3 joints is larger than this reader accepts"
                                        << 17;
    // Found by fuzzing (tests/fuzz/found/): an int64-sized count on a skeleton without channels, a
    // huge count of empty frames, and a second brace after a name.
    QTest::addRow("no channels, int64 frame count")
        << QByteArray("HIERARCHY\nROOT A\n{\nOFFSET 0 0 0\nCHANNELS 0\nEnd Site\n{\nOFFSET 0 1 0\n}\n}\nMOTION\n"
                      "Frames: 9223372036854775807\nFrame Time: 0.01\n")
        << "is larger than this reader accepts" << 12;
    QTest::addRow("no channels, 36 million frames")
        << QByteArray("HIERARCHY\nROOT A\n{\nOFFSET 0 0 0\nCHANNELS 0\n}\nMOTION\nFrames: 36736744\nFrame Time: 0.1\n")
        << "frame count 36736744 x 1 joints is larger than this reader accepts" << 8;
    QTest::addRow("no channels, 20 million frames")
        << QByteArray("HIERARCHY\nROOT A\n{\nOFFSET 0 0 0\nCHANNELS 0\n}\nMOTION\nFrames: 19999999\nFrame Time: 0.1\n")
        << "frame count 19999999 x 1 joints is larger than this reader accepts" << 8;
    QTest::addRow("two braces after a name")
        << withLine(6, "\tJOINT Spine{\t{") << "expected one '{' after the name of joint 'Spine'" << 6;
    QTest::addRow("no channels, trailing data")
        << QByteArray("HIERARCHY\nROOT A\n{\nOFFSET 0 0 0\n}\nMOTION\nFrames: 1\nFrame Time: 0.1\n1 2 3\n")
        << "expected end of file (the skeleton has no channels), found '1'" << 9;
    QTest::addRow("frame count overflow") << withLine(17, "Frames: 999999999999999999999")
                                          << "expected a frame count, found '999999999999999999999'" << 17;
    QTest::addRow("absurd nesting") << deepHierarchy(2000) << "hierarchy nested deeper than 256 joints" << 0;
    // Frame times: a negative one is refused, and one over a second (under 1 fps) is refused too: it is
    // milliseconds written as seconds (8.3333 for 120 fps), or a value no capture device writes, and
    // resampling it to a usual rate would make hundreds of frames per source frame.
    QTest::addRow("negative frame time") << withLine(18, "Frame Time: -0.0333333")
                                         << "Frame Time must be positive, found -0.0333333" << 18;
    QTest::addRow("frame time in milliseconds")
        << withLine(18, "Frame Time: 8.3333") << "Frame Time 8.3333 s is longer than 1 s" << 18;
    QTest::addRow("frame time 1000") << withLine(18, "Frame Time: 1000") << "Frame Time 1000 s is longer than 1 s"
                                     << 18;
    QTest::addRow("frame time 1e300") << withLine(18, "Frame Time: 1e300") << "is longer than 1 s" << 18;
    // Every channel at most once per joint: a repeated rotation axis is as wrong as a repeated position.
    QTest::addRow("repeated rotation channel") << withLine(9, "\t\tCHANNELS 3 Xrotation Xrotation Yrotation")
                                               << "channel Xrotation listed twice on joint 'Spine'" << 9;
    QTest::addRow("repeated rotation, not adjacent")
        << withLine(9, "\t\tCHANNELS 3 Zrotation Xrotation Zrotation") << "channel Zrotation listed twice" << 9;
    // What is not BVH text is named, and its bytes are not echoed.
    QTest::addRow("UTF-16 LE") << QByteArray("\xff\xfeH\0I\0E\0R\0", 10) << "UTF-16 text (save as UTF-8)" << 1;
    QTest::addRow("UTF-16 BE") << QByteArray("\xfe\xff\0H\0I\0E\0R", 10) << "UTF-16 text (save as UTF-8)" << 1;
    QTest::addRow("binary FBX") << QByteArray("Kaydara FBX Binary  \0\x1a\0\xe8\x1c\0\0", 27)
                                << "looks like an FBX file, not BVH" << 1;
    QTest::addRow("ASCII FBX") << QByteArray("; FBX 7.4.0 project file\nFBXHeaderExtension:  {\n")
                               << "looks like an FBX file, not BVH" << 1;
    QTest::addRow("binary data") << QByteArray("\x89PNG\r\n\x1a\n\0\0\0\rIHDR", 16) << "found binary data" << 1;
}

void TestBvhReader::rejectsMalformed()
{
    QFETCH(QByteArray, text);
    QFETCH(QString, messagePart);
    QFETCH(int, line);
    const auto clip = parseBvh(std::string_view(text.constData(), std::size_t(text.size())), "broken.bvh");
    QVERIFY2(!clip.ok(), "a malformed file was accepted");
    const QString shown = QString::fromStdString(ms::toDisplayString(clip.error()));
    QVERIFY2(shown.contains(messagePart), qPrintable("message was: " + shown));
    QVERIFY2(shown.startsWith("broken.bvh:"), qPrintable(shown));
    for (const char c : clip.error().message) // nothing but printable ASCII from the file is echoed
        QVERIFY2(static_cast<unsigned char>(c) >= 32 && static_cast<unsigned char>(c) < 127, qPrintable(shown));
    QVERIFY(clip.error().column >= 1);
    if (line > 0)
        QCOMPARE(clip.error().line, line);
    else
        QVERIFY(clip.error().line > 0);
}

void TestBvhReader::missingFileNamesTheFile()
{
    const auto clip = readBvh("/nonexistent/walk.bvh");
    QVERIFY(!clip.ok());
    const QString shown = QString::fromStdString(ms::toDisplayString(clip.error()));
    QVERIFY2(shown.contains("/nonexistent/walk.bvh") && shown.contains("cannot open"), qPrintable(shown));
    const auto folder = readBvh(ms::test::outputDir("bvh_reader"));
    QVERIFY(!folder.ok());
    QVERIFY(QString::fromStdString(folder.error().message).contains("folder"));
}

void TestBvhReader::readsTheBaseFile()
{
    const Clip clip = parseOrFail(base());
    QCOMPARE(clip.skeleton.size(), 3);
    QCOMPARE(clip.skeleton.jointCountWithoutEndSites(), 2);
    QVERIFY(clip.skeleton.joints[2].isEndSite);
    QCOMPARE(clip.skeleton.joints[2].parent, 1);
    QCOMPARE(clip.skeleton.channelCount(), 9);
    QCOMPARE(clip.frameCount, 2);
    QCOMPARE(clip.frameTime, 0.0333333);
    QVERIFY(clip.warnings.empty());
    QCOMPARE(clip.sourceChannels(1, 3), 5.0);
    QCOMPARE(clip.sourceChannels(1, 8), 35.0);
    QVERIFY(clip.skeleton.validate().empty());
    QCOMPARE(ms::test::name(clip.skeleton.rotationOrder(1).value()), ms::test::name(RotationOrder::Zxy));
}

void TestBvhReader::honoursEachJointsRotationOrder()
{
    QStringList lines = kBaseLines;
    lines[4] = "\tCHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation"; // ZYX
    lines[8] = "\t\tCHANNELS 3 Xrotation Zrotation Yrotation"; // XZY
    const Clip clip = parseOrFail(joined(lines));
    const Eigen::Quaterniond root = eulerToQuaternion(Eigen::Vector3d(degToRad(5), 0, 0), RotationOrder::Zyx);
    QVERIFY(ms::test::rotationDistance(clip.rotation(1, 0), root) < 1e-12);
    const Eigen::Quaterniond spine
        = eulerToQuaternion(Eigen::Vector3d(degToRad(15), degToRad(25), degToRad(35)), RotationOrder::Xzy);
    QVERIFY(ms::test::rotationDistance(clip.rotation(1, 1), spine) < 1e-12);
    QVERIFY(ms::test::near(clip.translation(1, 0), { 1, 90, 0 }, 1e-12));
}

void TestBvhReader::channelsInAnyOrderAndCount()
{
    // Positions after rotations on the root, three positions only on the child, a lone rotation.
    QStringList lines = kBaseLines;
    lines[4] = "\tCHANNELS 6 Yrotation Xrotation Zrotation Zposition Xposition Yposition";
    lines[8] = "\t\tCHANNELS 3 Xposition Yposition Zposition";
    lines.insert(12, "\t\t}");
    lines[9] = "\t\tJOINT Arm";
    lines.insert(11, "\t\t\tOFFSET 3 0 0");
    lines.insert(12, "\t\t\tCHANNELS 1 Zrotation");
    lines.insert(13, "\t\t\tEnd Site");
    lines.insert(14, "\t\t\t{");
    lines[15] = "\t\t\t\tOFFSET 1 0 0";
    lines[16] = "\t\t\t}";
    const int motion = int(lines.indexOf("MOTION"));
    lines[motion + 3] = "10 20 30 1 2 3 4 5 6 90";
    lines[motion + 4] = "10 20 30 1 2 3 4 5 6 45";
    const Clip clip = parseOrFail(joined(lines));
    QCOMPARE(clip.skeleton.size(), 4);
    QCOMPARE(clip.skeleton.channelCount(), 10);
    QVERIFY(ms::test::near(clip.translation(0, 0), { 2, 3, 1 }, 1e-12)); // Z X Y positions listed
    const Eigen::Quaterniond rootQ
        = eulerToQuaternion(Eigen::Vector3d(degToRad(10), degToRad(20), degToRad(30)), RotationOrder::Yxz);
    QVERIFY(ms::test::rotationDistance(clip.rotation(0, 0), rootQ) < 1e-12);
    QVERIFY(ms::test::near(clip.translation(0, 1), { 4, 5, 6 }, 1e-12));
    QVERIFY(ms::test::rotationDistance(clip.rotation(0, 2), axisRotation(Axis::Z, degToRad(90))) < 1e-12);
    QVERIFY(ms::test::near(forwardKinematics(clip, 0).positions[3],
        Eigen::Vector3d(2, 3, 1)
            + rootQ * (Eigen::Vector3d(4, 5, 6) + Eigen::Vector3d(3, 0, 0) + Eigen::Vector3d(0, 1, 0)),
        1e-9));
}

void TestBvhReader::acceptsNamedEndSitesAndBracesOnTheNameLine()
{
    QStringList lines = kBaseLines;
    lines[9] = "\t\tEnd Site Spine_end";
    lines[5] = "\tJOINT Spine {";
    lines.removeAt(6);
    const Clip clip = parseOrFail(joined(lines));
    QCOMPARE(clip.skeleton.joints[1].name, std::string("Spine"));
    QCOMPARE(clip.skeleton.joints[2].name, std::string("Spine_end"));
    QVERIFY(clip.skeleton.joints[2].isEndSite);
}

void TestBvhReader::readsSeveralRoots()
{
    QStringList lines = kBaseLines;
    const QStringList prop = { "ROOT Prop", "{", "\tOFFSET 1 2 3", "\tCHANNELS 3 Xposition Yposition Zposition",
        "\tEnd Site", "\t{", "\t\tOFFSET 0 1 0", "\t}", "}" };
    for (int i = 0; i < prop.size(); ++i)
        lines.insert(15 + i, prop[i]);
    const int motion = int(lines.indexOf("MOTION"));
    lines[motion + 3] += " 7 8 9";
    lines[motion + 4] += " 7 8 10";
    const Clip clip = parseOrFail(joined(lines));
    QCOMPARE(clip.skeleton.roots().size(), std::size_t(2));
    QCOMPARE(clip.skeleton.joints[3].name, std::string("Prop"));
    QVERIFY(ms::test::near(clip.translation(1, 3), { 7, 8, 10 }, 1e-12));
    QCOMPARE(clip.warnings.size(), std::size_t(1));
    QVERIFY(QString::fromStdString(clip.warnings[0]).contains("2 ROOTs"));
}

void TestBvhReader::keepsNamesWithSpacesColonsAndDots()
{
    QStringList lines = kBaseLines;
    lines[1] = "ROOT mixamorig:Hips  ";
    lines[5] = "\tJOINT Bip01 L Thigh.001";
    const Clip clip = parseOrFail(joined(lines));
    QCOMPARE(clip.skeleton.joints[0].name, std::string("mixamorig:Hips"));
    QCOMPARE(clip.skeleton.joints[1].name, std::string("Bip01 L Thigh.001"));
    // And they survive writing.
    const Clip back = parseOrFail(QByteArray::fromStdString(formatBvh(clip)));
    QCOMPARE(back.skeleton.joints[1].name, std::string("Bip01 L Thigh.001"));
}

void TestBvhReader::writerKeepsNamesReadable()
{
    // Names from other formats may be empty, hold line breaks or end in '{'; the writer turns them into
    // names the reader gives back unchanged.
    Clip clip = parseOrFail(base());
    clip.skeleton.joints[0].name = "Hips{";
    clip.skeleton.joints[1].name = "";
    clip.skeleton.joints[2].name = "tip\nend";
    const Clip back = parseOrFail(QByteArray::fromStdString(formatBvh(clip)));
    QCOMPARE(back.skeleton.joints[0].name, std::string("Hips_"));
    QCOMPARE(back.skeleton.joints[1].name, std::string("joint1"));
    QCOMPARE(back.skeleton.joints[2].name, std::string("tip end"));
    QVERIFY(back.sourceChannels == clip.sourceChannels);
}

void TestBvhReader::lineEndsDoNotMatter_data()
{
    QTest::addColumn<QByteArray>("text");
    QTest::addRow("CRLF") << joined(kBaseLines, "\r\n");
    QTest::addRow("CR only") << joined(kBaseLines, "\r");
    QTest::addRow("no final newline") << base().chopped(1);
    QTest::addRow("trailing spaces and tabs") << joined(kBaseLines, " \t\n");
    QTest::addRow("blank lines in motion") << withLine(18, "Frame Time: 0.0333333\n\n   \n");
    QTest::addRow("two-space indent") << QByteArray(base()).replace('\t', "  ");
}

void TestBvhReader::lineEndsDoNotMatter()
{
    QFETCH(QByteArray, text);
    const Clip want = parseOrFail(base());
    const Clip got = parseOrFail(text);
    QCOMPARE(got.frameCount, want.frameCount);
    QCOMPARE(got.skeleton.size(), want.skeleton.size());
    QVERIFY(got.sourceChannels == want.sourceChannels);
    // Line numbers in errors still count CR-only and CRLF line ends as one.
    QByteArray broken = text;
    broken.replace("10 20 30", "10 20 x");
    const auto error = parseBvh(std::string_view(broken.constData(), std::size_t(broken.size())), "e.bvh");
    QVERIFY(!error.ok());
    QVERIFY(error.error().line >= 19);
}

void TestBvhReader::acceptsBomLowerCaseKeywordsAndNumberForms()
{
    QByteArray text = "\xEF\xBB\xBF" + base().toLower();
    text.replace("hips", "Hips");
    text.replace("0 90 0 0 0 0 10 20 30", "+0 9e1 -0 .5 0. 1.87007e-05 1E1 2e+1 30");
    text.replace("frame time: 0.0333333", "frame time: 3.33333e-02");
    const Clip clip = parseOrFail(text);
    QCOMPARE(clip.skeleton.joints[0].name, std::string("Hips"));
    QCOMPARE(clip.sourceChannels(0, 1), 90.0);
    QCOMPARE(clip.sourceChannels(0, 3), 0.5);
    QCOMPARE(clip.sourceChannels(0, 5), 1.87007e-05);
    QCOMPARE(clip.sourceChannels(0, 7), 20.0);
    QVERIFY(std::abs(clip.frameTime - 0.0333333) < 1e-12); // not 3.3 s
}

void TestBvhReader::frameTimeZeroIsAssumedWithAWarning()
{
    const Clip clip = parseOrFail(withLine(18, "Frame Time: 0"));
    QVERIFY(std::abs(clip.fps() - 30.0) < 1e-9);
    QCOMPARE(clip.warnings.size(), std::size_t(1));
    QVERIFY(QString::fromStdString(clip.warnings[0]).contains("Frame Time"));
}

void TestBvhReader::framesZeroIsASkeleton()
{
    QStringList lines = kBaseLines.mid(0, 18);
    lines[16] = "Frames: 0";
    const Clip clip = parseOrFail(joined(lines));
    QCOMPARE(clip.frameCount, 0);
    QCOMPARE(clip.skeleton.size(), 3);
    QVERIFY(QString::fromStdString(clip.warnings.at(0)).contains("no frames"));
}

void TestBvhReader::surplusFramesAreKeptWithAWarning()
{
    const Clip clip = parseOrFail(withLine(17, "Frames: 1"));
    QCOMPARE(clip.frameCount, 2);
    QVERIFY(QString::fromStdString(clip.warnings.at(0)).contains("Frames: says 1 but the file has 2"));
}

void TestBvhReader::veryLongLines()
{
    // 2,000 joints of 6 channels: one 12,000-value line per frame.
    const int n = 2000;
    QByteArray text = "HIERARCHY\nROOT root\n{\nOFFSET 0 0 0\nCHANNELS 6 Xposition Yposition Zposition Zrotation "
                      "Xrotation Yrotation\n";
    for (int i = 0; i < n - 1; ++i)
        text += "JOINT j" + QByteArray::number(i)
            + "\n{\nOFFSET 1 0 0\nCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\nEnd "
              "Site\n{\nOFFSET 0 1 0\n}\n}\n";
    text += "}\nMOTION\nFrames: 2\nFrame Time: 0.01\n";
    for (int f = 0; f < 2; ++f) {
        QByteArray row;
        for (int c = 0; c < 6 * n; ++c)
            row += QByteArray::number(c % 7 + f) + ' ';
        text += row + '\n';
    }
    const Clip clip = parseOrFail(text);
    QCOMPARE(clip.skeleton.jointCountWithoutEndSites(), n);
    QCOMPARE(clip.sourceChannels.cols(), Eigen::Index(6 * n));
    QCOMPARE(clip.sourceChannels(1, 6 * n - 1), double((6 * n - 1) % 7 + 1));
}

void TestBvhReader::unaffectedByACommaDecimalLocale()
{
    // Both the C locale (strtod, printf) and the C++ global locale (streams) set to German.
    const char* german = std::setlocale(LC_ALL, "de_DE.UTF-8");
    QVERIFY2(german, "the de_DE.UTF-8 locale is missing: the README's install command generates it");
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.1f", 0.5);
    QCOMPARE(QByteArray(buffer), QByteArray("0,5")); // the locale is really in effect
    const std::locale previous = std::locale::global(std::locale("de_DE.UTF-8"));

    const Clip clip = parseOrFail(withLine(19, "0.25 90.5 0 1.5e1 0 0 10 20 30"));
    QCOMPARE(clip.sourceChannels(0, 0), 0.25);
    QCOMPARE(clip.sourceChannels(0, 3), 15.0);
    const std::string written = formatBvh(clip);
    QVERIFY(written.find("0.25 90.5") != std::string::npos);
    QVERIFY(written.find("0,25") == std::string::npos);

    std::locale::global(previous);
    std::setlocale(LC_ALL, "C");
}

void TestBvhReader::readsCmuClip()
{
    const auto clip = readBvh(ms::test::assimpModels() / "BVH/01_01.bvh");
    QVERIFY2(clip.ok(), clip.ok() ? "" : ms::toDisplayString(clip.error()).c_str());
    QCOMPARE(clip->skeleton.jointCountWithoutEndSites(), 31);
    QCOMPARE(clip->frameCount, 2752);
    QVERIFY(std::abs(clip->fps() - 120.0) < 0.01);
    QCOMPARE(clip->skeleton.joints[0].name, std::string("Hips"));
    QCOMPARE(ms::test::name(clip->skeleton.rotationOrder(1).value()), ms::test::name(RotationOrder::Zyx));
    QCOMPARE(ms::test::name(guessUnit(standingHeight(*clip))), ms::test::name(LengthUnit::CmuUnit));
    QVERIFY(clip->warnings.empty());
}

void TestBvhReader::readsBoxingClip()
{
    // Declares 3069 frames and holds 3070: all are kept, with a warning.
    const auto clip = readBvh(ms::test::assimpModels() / "BVH/Boxing_Toes.bvh");
    QVERIFY2(clip.ok(), clip.ok() ? "" : ms::toDisplayString(clip.error()).c_str());
    QCOMPARE(clip->frameCount, 3070);
    QVERIFY(std::abs(clip->fps() - 100.0) < 1e-9);
    QCOMPARE(ms::test::name(clip->skeleton.rotationOrder(1).value()), ms::test::name(RotationOrder::Zxy));
    QCOMPARE(ms::test::name(guessUnit(standingHeight(*clip))), ms::test::name(LengthUnit::Centimetre));
    QCOMPARE(clip->warnings.size(), std::size_t(1));
}

void TestBvhReader::wideSkeletonAndDuplicateNames()
{
    // 100,000 joints side by side under one root (an 8 MB hierarchy), two of them sharing a name: the
    // reader must keep them all, in order, and warn about the shared name once. (Its cost per joint is
    // measured by bench_bvh --wide; a lookup per joint over all earlier ones made this take 18 s.)
    const int n = 100000;
    QByteArray text = "HIERARCHY\nROOT Root\n{\nOFFSET 0 0 0\nCHANNELS 3 Zrotation Xrotation Yrotation\n";
    for (int i = 0; i < n; ++i) {
        const QByteArray name = i == n - 1 ? QByteArray("joint_17") : "joint_" + QByteArray::number(i);
        text += "JOINT " + name + "\n{\nOFFSET " + QByteArray::number(i) + " 1 0\nCHANNELS 1 Xrotation\n}\n";
    }
    text += "}\nMOTION\nFrames: 1\nFrame Time: 0.1\n0 0 0";
    for (int i = 0; i < n; ++i)
        text += " " + QByteArray::number(i % 90);
    text += "\n";
    const Clip clip = parseOrFail(text);
    QCOMPARE(clip.skeleton.size(), n + 1);
    QCOMPARE(clip.skeleton.channelCount(), n + 3);
    QCOMPARE(clip.skeleton.joints[n].name, std::string("joint_17"));
    QCOMPARE(clip.skeleton.joints[n].parent, 0);
    QCOMPARE(clip.skeleton.joints[n].offset.x(), double(n - 1));
    QCOMPARE(clip.skeleton.find("joint_17"), 18); // the first of the two
    QCOMPARE(clip.warnings.size(), std::size_t(1));
    QCOMPARE(QString::fromStdString(clip.warnings[0]),
        QString("joint name 'joint_17' is used twice; channels are bound by position"));
    QVERIFY(ms::test::rotationDistance(clip.rotation(0, n), axisRotation(Axis::X, degToRad((n - 1) % 90))) < 1e-12);
}

void TestBvhReader::readingFilesInTurnMatchesParsingTheirBytes()
{
    // readBvh reuses one buffer per thread from file to file: a long file, then a short one, then a
    // missing one, then the long one again must each read as their own bytes parse.
    const auto dir = ms::test::outputDir("bvh_reader");
    const auto small = dir / "small.bvh";
    {
        std::ofstream out(small, std::ios::binary);
        const QByteArray text = base();
        out.write(text.constData(), text.size());
    }
    const auto large = ms::test::assimpModels() / "BVH/01_01.bvh";
    for (const auto& file : { large, small, dir / "missing.bvh", large, small }) {
        const auto fromFile = readBvh(file);
        std::ifstream in(file, std::ios::binary);
        if (!in) {
            QVERIFY(!fromFile.ok());
            QVERIFY(QString::fromStdString(ms::toDisplayString(fromFile.error())).contains("missing.bvh"));
            continue;
        }
        const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        const auto fromBytes = parseBvh(bytes, file);
        QVERIFY(fromFile.ok() && fromBytes.ok());
        QCOMPARE(fromFile->frameCount, fromBytes->frameCount);
        QCOMPARE(fromFile->skeleton.size(), fromBytes->skeleton.size());
        QVERIFY(fromFile->sourceChannels == fromBytes->sourceChannels);
        QCOMPARE(fromFile->warnings, fromBytes->warnings);
    }
}

QTEST_APPLESS_MAIN(TestBvhReader)
#include "tst_bvh_reader.moc"
