#pragma once
// What the studio's stylizing tests share: dropping files on a widget as a file manager does, the
// joint-position difference of two clips, and running `motionstyle stylize` as a process to compare
// the studio's results with.

#include "io/clip.h"
#include "io/kinematics.h"

#include <QCoreApplication>
#include <QDir>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QMimeData>
#include <QProcess>
#include <QString>
#include <QStringList>
#include <QUrl>
#include <QWidget>

#include <algorithm>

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

} // namespace ms::test
