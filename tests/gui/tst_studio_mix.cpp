// The body-mix dock and the export dialog under Xvfb with the shipped models: two samples of a
// generated walk, the mix of sample 1's upper body over the content's legs shown as one more result
// (legs bit for bit the content's, arms sample 1's, remade when the choice or the results change);
// Export This Result writes only the active viewport's sample as FBX, which reads back on the
// content's skeleton; a second export asks before overwriting; Export all writes the mix too; the
// choice is undone and redone with the workspace.

#include "gui/gui_test_main.h"
#include "gui/studio_test_utils.h"
#include "io/bvh.h"
#include "io/clip_file.h"
#include "io/joint_map.h"
#include "model/synthetic_clip.h"
#include "render/scene_view.h"
#include "test_utils.h"
#include "widgets/export_dialog.h"
#include "widgets/main_window.h"
#include "widgets/mix_panel.h"
#include "widgets/session/stylize_job.h"
#include "widgets/session/workspace.h"
#include "widgets/style_panel.h"

#include <QAbstractButton>
#include <QAction>
#include <QApplication>
#include <QCheckBox>
#include <QComboBox>
#include <QDir>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QMessageBox>
#include <QMimeData>
#include <QSlider>
#include <QTest>
#include <QTimer>
#include <QUrl>

#include <filesystem>
#include <functional>
#include <memory>

namespace {

using ms::test::dropOn;

namespace fs = std::filesystem;
using ms::io::BodySlot;

// Calls `f` with the first visible top-level widget named `name` once it shows (a modal dialog's own
// event loop runs the timer), for up to 20 s.
void whenShown(const QString& name, std::function<void(QWidget*)> f, int tries = 1000)
{
    QTimer::singleShot(20, [name, f, tries] {
        for (QWidget* w : QApplication::topLevelWidgets())
            if (w->isVisible() && w->objectName() == name) {
                f(w);
                return;
            }
        if (tries > 0)
            whenShown(name, f, tries - 1);
    });
}

// The joints of the slots from `first` to `last` (inclusive) on the skeleton.
std::vector<int> slotJoints(const ms::io::JointMap& map, BodySlot first, BodySlot last)
{
    std::vector<int> out;
    for (int s = int(first); s <= int(last); ++s)
        if (map[BodySlot(s)] >= 0)
            out.push_back(map[BodySlot(s)]);
    return out;
}

// Every frame's local rotation and translation of `joints` in `a` equal `b`'s exactly.
bool sameJoints(const ms::io::Clip& a, const ms::io::Clip& b, const std::vector<int>& joints)
{
    if (a.frameCount != b.frameCount || a.skeleton.size() != b.skeleton.size())
        return false;
    for (int f = 0; f < a.frameCount; ++f)
        for (int j : joints)
            if (a.rotation(f, j).coeffs() != b.rotation(f, j).coeffs() || a.translation(f, j) != b.translation(f, j)) {
                qInfo("frame %d: joint %s differs", f, a.skeleton.joints[std::size_t(j)].name.c_str());
                return false;
            }
    return true;
}

} // namespace

class TestStudioMix : public QObject
{
    Q_OBJECT

private slots:
    void initTestCase();
    void cleanupTestCase();
    void mixShowsUpperSampleOverContentLegs();
    void mixFollowsTheChoiceAndTheResults();
    void mixFollowsALiveDrag();
    void exportThisResultAsFbx();
    void exportAllWritesTheMix();
    void dockShowsAGivenMix();

private:
    ms::widgets::MixPanel* mixPanel() const { return m_window->mixPanel(); }
    bool waitForResults(int samples, unsigned long long seed)
    {
        return QTest::qWaitFor(
            [&] {
                const auto& r = m_window->styling().results();
                return !m_window->styling().runner()->busy() && int(r.size()) == samples && r.front().seed == seed;
            },
            600000);
    }
    const ms::io::Clip& content() const { return *m_window->document().library().at(0).clip; }
    const ms::io::Clip& sample(int i) const { return *m_window->styling().results()[std::size_t(i)].clip.clip; }

    fs::path m_dir;
    QString m_content;
    ms::io::JointMap m_map;
    std::vector<int> m_legs, m_arms;
    std::unique_ptr<ms::widgets::MainWindow> m_window;
};

void TestStudioMix::initTestCase()
{
    m_dir = ms::test::outputDir("studio_mix");
    fs::remove_all(m_dir / "export");
    fs::remove_all(m_dir / "all");
    m_content = QString::fromStdString((m_dir / "generated_walk.bvh").string());
    const ms::io::Clip walk = ms::model::syntheticBandaiClip(90, 0.01, true);
    QVERIFY(ms::io::writeBvh(walk, m_content.toStdString()).ok());
    // The joints as the studio reads the file (the writer adds end sites, which shift the indices).
    auto read = ms::io::readClip(m_content.toStdString());
    QVERIFY(read.ok());
    auto map = ms::io::detectJointMap(read->skeleton);
    QVERIFY(map.ok());
    m_map = *map;
    m_legs = slotJoints(m_map, BodySlot::Hips, BodySlot::RightToes);
    m_arms = slotJoints(m_map, BodySlot::Neck, BodySlot::RightHand);
    QVERIFY(m_legs.size() >= 7 && m_arms.size() >= 8);

    m_window = std::make_unique<ms::widgets::MainWindow>();
    m_window->show();
    QVERIFY(QTest::qWaitForWindowExposed(m_window.get()));
    QVERIFY(QTest::qWaitFor([&] { return m_window->styling().runner()->labels().contains("elderly"); }, 300000));
    ms::widgets::StylePanel* panel = m_window->stylePanel();
    QVERIFY(panel->setLabel("elderly"));
    panel->setSamples(2);
    panel->setSeed(5);
    QVERIFY(dropOn(*panel->contentSlot(), m_content));
    QVERIFY(waitForResults(2, 5));
    QCOMPARE(m_window->document().library().at(0).path, m_content);
}

void TestStudioMix::cleanupTestCase()
{
    m_window.reset();
}

void TestStudioMix::mixShowsUpperSampleOverContentLegs()
{
    QVERIFY(!m_window->styling().mixResult());
    QCOMPARE(m_window->sceneView()->gridSize(), 3);
    QCOMPARE(mixPanel()->sampleCount(), 2);
    // The user's clicks: upper body from sample 1, lower from the content, then on.
    mixPanel()->upperBox()->setCurrentIndex(mixPanel()->upperBox()->findText("Sample 1"));
    mixPanel()->lowerBox()->setCurrentIndex(mixPanel()->lowerBox()->findText("Content"));
    mixPanel()->enabledBox()->setChecked(true);
    QVERIFY(m_window->styling().mixResult());
    const ms::session::StylizeResult& mix = *m_window->styling().mixResult();
    QCOMPARE(mix.style, QString::fromUtf8("mix: upper sample 1 \u00b7 lower content"));
    QCOMPARE(mix.fileStem, QString("generated_walk_mix_upper-label-elderly-s5_lower-content"));
    QCOMPARE(mix.extension, QString(".bvh"));
    QVERIFY(mixPanel()->status().isEmpty());
    // Legs and hips are the content's, neck, head and arms sample 1's, bit for bit.
    QVERIFY(sameJoints(*mix.clip.clip, content(), m_legs));
    QVERIFY(sameJoints(*mix.clip.clip, sample(0), m_arms));
    // ... and the two differ there, or the checks above prove nothing.
    QVERIFY(!sameJoints(content(), sample(0), m_arms));
    QVERIFY(!sameJoints(content(), sample(0), m_legs));
    // One more viewport, after the samples, showing the mix.
    QCOMPARE(m_window->sceneView()->gridSize(), 4);
    const auto& rows = m_window->document().library().rowsIn(3);
    QCOMPARE(int(rows.size()), 1);
    QVERIFY(m_window->document().library().at(rows.front()).clip == mix.clip.clip);
    QCOMPARE(int(m_window->styling().exportableResults().size()), 3);
    // For a look at the docks (the viewports may come out black in a widget grab), once laid out.
    QTest::qWait(200);
    m_window->grab().save(QString::fromStdString((m_dir / "window_with_mix.png").string()));
}

void TestStudioMix::mixFollowsTheChoiceAndTheResults()
{
    // The lower body from sample 2 now.
    mixPanel()->lowerBox()->setCurrentIndex(mixPanel()->lowerBox()->findText("Sample 2"));
    QVERIFY(m_window->styling().mixResult());
    QVERIFY(sameJoints(*m_window->styling().mixResult()->clip.clip, sample(1), m_legs));
    QVERIFY(sameJoints(*m_window->styling().mixResult()->clip.clip, sample(0), m_arms));
    QCOMPARE(m_window->styling().mixResult()->fileStem,
        QString("generated_walk_mix_upper-label-elderly-s5_lower-label-elderly-s6"));
    // New results: the mix is remade from them.
    m_window->stylePanel()->setSeed(9);
    QVERIFY(waitForResults(2, 9));
    QVERIFY(m_window->styling().mixResult());
    QVERIFY(sameJoints(*m_window->styling().mixResult()->clip.clip, sample(1), m_legs));
    QVERIFY(sameJoints(*m_window->styling().mixResult()->clip.clip, sample(0), m_arms));
    QCOMPARE(m_window->sceneView()->gridSize(), 4);
    // Back to the content's legs; off removes it from the grid and the export list.
    mixPanel()->lowerBox()->setCurrentIndex(mixPanel()->lowerBox()->findText("Content"));
    QVERIFY(sameJoints(*m_window->styling().mixResult()->clip.clip, content(), m_legs));
    mixPanel()->enabledBox()->setChecked(false);
    QVERIFY(!m_window->styling().mixResult());
    QCOMPARE(int(m_window->styling().exportableResults().size()), 2);
    QCOMPARE(m_window->sceneView()->gridSize(), 3);
    // The choice is a workspace step: undo brings the mix back, redo takes it off again.
    m_window->styling().undo();
    QVERIFY(m_window->styling().mixResult());
    QVERIFY(mixPanel()->enabledBox()->isChecked());
    QVERIFY(m_window->styling().workspace()->state().mix.enabled);
    QVERIFY(sameJoints(*m_window->styling().mixResult()->clip.clip, content(), m_legs));
    m_window->styling().redo();
    QVERIFY(!m_window->styling().mixResult());
    QVERIFY(!mixPanel()->enabledBox()->isChecked());
    mixPanel()->enabledBox()->setChecked(true);
    QVERIFY(m_window->styling().mixResult());
}

// Dragging the strength slider updates the samples live; the mix is remade from them in its own
// viewport (no new layout), and after the release from the full results.
void TestStudioMix::mixFollowsALiveDrag()
{
    QVERIFY(m_window->styling().mixResult());
    auto* strength = m_window->stylePanel()->findChild<QSlider*>(QStringLiteral("styleStrength"));
    QVERIFY(strength);
    const int cells = m_window->sceneView()->gridSize();
    const int before = m_window->styling().liveUpdatesShown();
    const ms::io::Clip* mixBefore = m_window->styling().mixResult()->clip.clip.get();
    const ms::io::Clip* sampleBefore = &sample(0);
    strength->setSliderDown(true);
    for (int v : { 90, 80, 70, 60, 50 }) {
        strength->setValue(v);
        QTest::qWait(30);
    }
    QVERIFY(QTest::qWaitFor(
        [&] { return m_window->styling().liveUpdatesShown() > before && !m_window->styling().runner()->busy(); },
        600000));
    QVERIFY(&sample(0) != sampleBefore);
    QVERIFY(m_window->styling().mixResult()->clip.clip.get() != mixBefore);
    QVERIFY(sameJoints(*m_window->styling().mixResult()->clip.clip, sample(0), m_arms));
    QVERIFY(sameJoints(*m_window->styling().mixResult()->clip.clip, content(), m_legs));
    QVERIFY(!sameJoints(*mixBefore, sample(0), m_arms)); // the live samples moved the arms
    QCOMPARE(m_window->sceneView()->gridSize(), cells);
    const auto& rows = m_window->document().library().rowsIn(cells - 1);
    QCOMPARE(int(rows.size()), 1);
    QVERIFY(m_window->document().library().at(rows.front()).clip == m_window->styling().mixResult()->clip.clip);
    // The release restyles on the full path; then back to full strength for the next cases.
    strength->setSliderDown(false);
    QVERIFY(QTest::qWaitFor([&] { return !m_window->styling().restyling(); }, 600000));
    QVERIFY(sameJoints(*m_window->styling().mixResult()->clip.clip, sample(0), m_arms));
    strength->setValue(100);
    QVERIFY(QTest::qWaitFor([&] { return !m_window->styling().restyling(); }, 600000));
    QVERIFY(sameJoints(*m_window->styling().mixResult()->clip.clip, sample(0), m_arms));
}

void TestStudioMix::exportThisResultAsFbx()
{
    const QString dir = QString::fromStdString((m_dir / "export").string());
    auto* action = m_window->findChild<QAction*>("exportThisResultAction");
    QVERIFY(action);
    m_window->sceneView()->setActiveCell(2); // sample 2
    std::vector<int> checked;
    whenShown("exportDialog", [&](QWidget* w) {
        auto* dialog = qobject_cast<ms::widgets::ExportDialog*>(w);
        checked = dialog->checkedItems();
        dialog->grab().save(QString::fromStdString((m_dir / "export_dialog.png").string()));
        dialog->setExtension(".fbx");
        dialog->setFolder(dir);
        dialog->accept();
    });
    action->trigger();
    QCOMPARE(checked, std::vector<int> { 1 });
    const QString name = m_window->styling().results()[1].fileStem + ".fbx";
    QCOMPARE(name, QString("generated_walk_label-elderly_s10.fbx"));
    QCOMPARE(QDir(dir).entryList(QDir::Files), QStringList { name });
    auto back = ms::io::readClip((dir + "/" + name).toStdString());
    QVERIFY2(back.ok(), back.ok() ? "" : back.error().message.c_str());
    QCOMPARE(back->skeleton.size(), content().skeleton.size()); // FBX keeps the end sites as nodes
    QCOMPARE(back->frameCount, content().frameCount);
    for (const ms::io::Joint& j : content().skeleton.joints)
        QVERIFY2(j.isEndSite || back->skeleton.find(j.name) >= 0, j.name.c_str());

    // Again: the file exists, so one question lists it; Cancel leaves it as it was.
    const auto before = fs::last_write_time(m_dir / "export" / name.toStdString());
    QString question, format;
    whenShown("exportDialog", [&](QWidget* w) {
        auto* dialog = qobject_cast<ms::widgets::ExportDialog*>(w);
        format = dialog->extension();
        dialog->accept();
    });
    whenShown("overwriteResultsQuestion", [&](QWidget* w) {
        auto* box = qobject_cast<QMessageBox*>(w);
        question = box->text();
        box->button(QMessageBox::Cancel)->click();
    });
    action->trigger();
    QCOMPARE(format, QString(".fbx")); // the last format, remembered
    QVERIFY2(question.contains(name), qPrintable(question));
    QVERIFY(fs::last_write_time(m_dir / "export" / name.toStdString()) == before);
}

void TestStudioMix::exportAllWritesTheMix()
{
    const QString dir = QString::fromStdString((m_dir / "all").string());
    QVERIFY(m_window->styling().exportResults(dir, ".glb"));
    QStringList expected;
    for (const ms::session::StylizeResult* r : m_window->styling().exportableResults())
        expected << r->fileStem + ".glb";
    expected.sort();
    QCOMPARE(QDir(dir).entryList(QDir::Files, QDir::Name), expected);
    QVERIFY(expected.contains("generated_walk_mix_upper-label-elderly-s9_lower-content.glb"));
    auto mix = ms::io::readClip((dir + "/generated_walk_mix_upper-label-elderly-s9_lower-content.glb").toStdString());
    QVERIFY(mix.ok());
    QCOMPARE(mix->frameCount, content().frameCount);
    // No temporaries left beside them.
    QCOMPARE(QDir(dir).entryList(QDir::AllEntries | QDir::NoDotAndDotDot | QDir::Hidden).size(), expected.size());
}

// What undo or a project file hands the dock comes back from it unchanged, favourites included,
// without a changed() signal; the user's next choice signals.
void TestStudioMix::dockShowsAGivenMix()
{
    ms::widgets::MixPanel panel;
    panel.setSampleCount(2);
    int changes = 0;
    connect(&panel, &ms::widgets::MixPanel::changed, this, [&] { ++changes; });
    using Ref = ms::session::ResultRef;
    const ms::session::BodyMix given { true, Ref { Ref::Kind::Favourite, 1 }, Ref { Ref::Kind::Sample, 3 } };
    panel.setBodyMix(given);
    QVERIFY(panel.bodyMix() == given);
    QCOMPARE(changes, 0);
    QCOMPARE(panel.upperBox()->currentText(), QString("Favourite 2"));
    QCOMPARE(panel.lowerBox()->currentText(), QString("Sample 4")); // kept though past the two samples
    panel.setFavouriteCount(3);
    panel.setSampleCount(1);
    QVERIFY(panel.bodyMix() == given);
    panel.lowerBox()->setCurrentIndex(panel.lowerBox()->findText("Content"));
    QCOMPARE(changes, 1);
    QCOMPARE(panel.bodyMix().lower.kind, Ref::Kind::Content);
    // A sample that is not there is an error the dock shows, not a mix.
    ms::session::ResultMixer mixer;
    auto none = mixer.mix(m_content, std::make_shared<const ms::io::Clip>(content()), m_window->styling().results(),
        { true, Ref { Ref::Kind::Sample, 5 }, Ref {} });
    QVERIFY(!none.ok());
    QVERIFY2(
        QString::fromStdString(none.error().message).contains("sample 6 is not there"), none.error().message.c_str());
}

int main(int argc, char** argv)
{
    if (!ms::test::prepareGuiTest("studio_mix"))
        return ms::test::kNoDisplay;
    QApplication app(argc, argv);
    QApplication::setOrganizationName(QStringLiteral("MotionStyleTest"));
    QApplication::setApplicationName(QStringLiteral("tst_studio_mix"));
    TestStudioMix test;
    QTEST_SET_MAIN_SOURCE_PATH
    return QTest::qExec(&test, argc, argv);
}

#include "tst_studio_mix.moc"
