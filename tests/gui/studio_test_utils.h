#pragma once
// What the studio's stylizing tests share: dropping files on a widget as a file manager does, the
// joint-position difference of two clips, running `motionstyle stylize` as a process and comparing
// the studio's results with the files it wrote.

#include "io/clip.h"
#include "io/clip_file.h"
#include "io/kinematics.h"
#include "widgets/main_window.h"
#include "widgets/session/stylize_job.h"
#include "widgets/session/workspace.h"
#include "widgets/style_controller.h"

#include <QCoreApplication>
#include <QDir>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QFileInfo>
#include <QMimeData>
#include <QProcess>
#include <QString>
#include <QStringList>
#include <QTest>
#include <QUrl>
#include <QWidget>

#include <algorithm>
#include <vector>

namespace ms::test {

// Sends `target` the drag-enter and drop of `file` a file manager would; true when both are accepted.
inline bool dropOn(QWidget& target, const QString& file)
{
    QMimeData mime;
    mime.setUrls({ QUrl::fromLocalFile(file) });
    QDragEnterEvent enter(QPoint(10, 10), Qt::CopyAction, &mime, Qt::LeftButton, Qt::NoModifier);
    QCoreApplication::sendEvent(&target, &enter);
    if (!enter.isAccepted())
        return false;
    QDropEvent drop(QPointF(10, 10), Qt::CopyAction, &mime, Qt::LeftButton, Qt::NoModifier);
    QCoreApplication::sendEvent(&target, &drop);
    return drop.isAccepted();
}

// The largest joint position difference over all frames, divided by b's standing height.
inline double relativeError(const io::Clip& a, const io::Clip& b)
{
    if (a.frameCount != b.frameCount || a.skeleton.joints.size() != b.skeleton.joints.size())
        return 1e9;
    double worst = 0;
    for (int f = 0; f < a.frameCount; ++f) {
        const io::GlobalPose pa = io::forwardKinematics(a, f), pb = io::forwardKinematics(b, f);
        for (std::size_t j = 0; j < pa.positions.size(); ++j)
            worst = std::max(worst, (pa.positions[j] - pb.positions[j]).norm());
    }
    return worst / io::standingHeight(b);
}

// `CLI stylize CONTENT ARGS... -o DIR --force`: the BVH files it wrote, by name (empty on failure,
// with its error output logged).
inline QStringList runStylize(const QString& cli, const QString& content, const QStringList& args, const QString& dir)
{
    QProcess p;
    p.start(cli, QStringList { "stylize", content } + args + QStringList { "-o", dir, "--force" });
    if (!p.waitForFinished(300000) || p.exitCode() != 0) {
        qWarning("%s", p.readAllStandardError().constData());
        return {};
    }
    QStringList files = QDir(dir).entryList({ "*.bvh" }, QDir::Files, QDir::Name);
    for (QString& f : files)
        f = dir + "/" + f;
    return files;
}

// The studio's results are the files `motionstyle stylize` wrote: the same names, and joint positions
// within 1e-4 of the height (a failure is reported in the calling test).
inline void compareWithFiles(const std::vector<session::StylizeResult>& results, const QStringList& files)
{
    QCOMPARE(int(results.size()), int(files.size()));
    for (std::size_t i = 0; i < results.size(); ++i) {
        QCOMPARE(QFileInfo(files[int(i)]).fileName(), results[i].fileStem + results[i].extension);
        auto file = io::readClip(files[int(i)].toStdString());
        QVERIFY(file.ok());
        const double e = relativeError(*results[i].clip.clip, *file);
        QVERIFY2(e <= 1e-4, qPrintable(QStringLiteral("sample %1: %2 of the height").arg(i).arg(e)));
    }
}

// Waits (up to 10 min: the first job loads the models) until `w` restyles no more and shows as many
// samples and favourites as its workspace asks for.
inline bool waitIdle(widgets::MainWindow& w)
{
    return QTest::qWaitFor(
        [&] {
            const widgets::StyleController& s = w.styling();
            return !s.restyling() && !s.results().empty()
                && int(s.results().size()) == s.workspace()->state().style.samples
                && s.favouriteResults().size() == s.workspace()->state().favourites.size();
        },
        600000);
}

} // namespace ms::test
