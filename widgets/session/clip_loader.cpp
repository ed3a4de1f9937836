#include "widgets/session/clip_loader.h"

#include "io/clip_file.h"
#include "io/kinematics.h"
#include "widgets/session/document.h"

#include <QCoreApplication>
#include <QFile>
#include <QFileInfo>
#include <QtConcurrent/QtConcurrentRun>

namespace ms::session {

namespace {

QString unitNameOf(const render::DisplayScale& scale)
{
    if (scale.unit == io::LengthUnit::Unknown)
        return QCoreApplication::translate("ms::session", "unknown unit (shown %1 m tall)")
            .arg(scale.standingHeight, 0, 'f', 2);
    const std::string_view name = io::toString(scale.unit);
    return QString::fromUtf8(name.data(), qsizetype(name.size()));
}

} // namespace

Result<LibraryClip> loadClip(const QString& path)
{
    Result<io::Clip> read = io::readClip(std::filesystem::path(QFile::encodeName(path).toStdString()));
    if (!read)
        return read.error();
    if (read->frameCount <= 0)
        return makeError(Error::Kind::Unsupported, "the file has no animation frames", read->sourcePath);
    return libraryClip(std::move(read).value(), path);
}

LibraryClip libraryClip(io::Clip clip, const QString& path)
{
    LibraryClip out;
    out.path = path;
    out.clip = std::make_shared<const io::Clip>(std::move(clip));
    auto geometry = std::make_shared<const render::SkeletonGeometry>(out.clip);
    out.analysis = std::make_shared<const render::ClipAnalysis>(render::analyseClip(*geometry));
    out.unitName = unitNameOf(geometry->scale());
    out.geometry = std::move(geometry);
    return out;
}

QString clipSummary(const io::Clip& clip, const QString& unitName)
{
    return QCoreApplication::translate("ms::session", "%1 joints, %2 frames at %3 fps, %4")
        .arg(clip.skeleton.jointCountWithoutEndSites())
        .arg(clip.frameCount)
        .arg(clip.fps(), 0, 'g', 4)
        .arg(unitName);
}

ClipLoader::ClipLoader(QObject* parent)
    : QObject(parent)
{
    connect(&m_watcher, &QFutureWatcher<Outcome>::finished, this, &ClipLoader::onFinished);
}

ClipLoader::~ClipLoader()
{
    m_watcher.waitForFinished();
}

void ClipLoader::load(const QString& path, int cell, int batch)
{
    m_queue.push_back({ path, cell, batch });
    if (!m_running)
        startNext();
}

void ClipLoader::waitForAll()
{
    while (m_running) {
        m_watcher.waitForFinished();
        onFinished();
    }
}

void ClipLoader::startNext()
{
    if (m_queue.empty()) {
        emit idle();
        return;
    }
    m_running = m_queue.front();
    m_queue.pop_front();
    emit started(m_running->path, QFileInfo(m_running->path).size());
    m_watcher.setFuture(QtConcurrent::run([path = m_running->path] {
        Outcome o;
        Result<LibraryClip> r = loadClip(path);
        if (r)
            o.clip = std::move(r).value();
        else
            o.error = printable(toDisplayString(r.error()));
        return o;
    }));
}

void ClipLoader::onFinished()
{
    if (!m_running || !m_watcher.isFinished())
        return;
    const Job job = *m_running;
    Outcome o = m_watcher.result();
    m_running.reset();
    if (o.clip)
        emit loaded(*o.clip, job.cell, job.batch);
    else
        emit failed(job.path, o.error, job.cell, job.batch);
    startNext();
}

} // namespace ms::session
