#include "widgets/clip_loader.h"

#include "io/clip_file.h"

#include <QCoreApplication>
#include <QFile>

namespace ms::widgets {

Result<std::shared_ptr<const io::Clip>> loadClipFile(const QString& path)
{
    Result<io::Clip> clip = io::readClip(std::filesystem::path(QFile::encodeName(path).toStdString()));
    if (!clip)
        return clip.error();
    if (clip->frameCount <= 0)
        return makeError(Error::Kind::Unsupported, "the file has no animation frames", clip->sourcePath);
    return std::shared_ptr<const io::Clip>(std::make_shared<io::Clip>(std::move(clip).value()));
}

QString clipSummary(const io::Clip& clip, const QString& unitName)
{
    return QCoreApplication::translate("ms::widgets", "%1 joints, %2 frames at %3 fps, %4")
        .arg(clip.skeleton.jointCountWithoutEndSites())
        .arg(clip.frameCount)
        .arg(clip.fps(), 0, 'g', 4)
        .arg(unitName);
}

} // namespace ms::widgets
