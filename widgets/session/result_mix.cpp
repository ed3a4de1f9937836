#include "widgets/session/result_mix.h"

#include "io/body_mix.h"
#include "model/style_sources.h"
#include "widgets/session/clip_loader.h"

#include <QFile>
#include <QFileInfo>

namespace ms::session {

namespace {

struct Side {
    const io::Clip* clip = nullptr;
    const StylizeResult* result = nullptr; // null for the content
};

Result<Side> pick(const ResultRef& ref, const std::shared_ptr<const io::Clip>& content,
    const std::vector<StylizeResult>& samples, const std::vector<StylizeResult>& favourites)
{
    if (ref.kind == ResultRef::Kind::Content) {
        if (!content)
            return makeError(Error::Kind::Usage, "there is no content clip to mix");
        return Side { content.get(), nullptr };
    }
    const std::vector<StylizeResult>& list = ref.kind == ResultRef::Kind::Sample ? samples : favourites;
    if (ref.index < 0 || ref.index >= int(list.size()) || !list[std::size_t(ref.index)].clip.clip)
        return makeError(Error::Kind::Usage,
            resultRefName(ref).toStdString() + " is not there (" + std::to_string(list.size())
                + (ref.kind == ResultRef::Kind::Sample ? " sample" : " favourite") + (list.size() == 1 ? ")" : "s)"));
    const StylizeResult& r = list[std::size_t(ref.index)];
    return Side { r.clip.clip.get(), &r };
}

// The part of a result's stem after CONTENT_ ("label-elderly_s5"), dashed: "label-elderly-s5".
QString sideToken(const Side& side)
{
    if (!side.result)
        return QStringLiteral("content");
    QString stem = side.result->sourceStem;
    return stem.replace(QLatin1Char('_'), QLatin1Char('-'));
}

} // namespace

QString resultRefName(const ResultRef& ref)
{
    switch (ref.kind) {
    case ResultRef::Kind::Content: return QStringLiteral("content");
    case ResultRef::Kind::Sample: return QStringLiteral("sample %1").arg(ref.index + 1);
    case ResultRef::Kind::Favourite: return QStringLiteral("favourite %1").arg(ref.index + 1);
    }
    return {};
}

Result<StylizeResult> ResultMixer::mix(const QString& contentPath, const std::shared_ptr<const io::Clip>& content,
    const std::vector<StylizeResult>& samples, const BodyMix& mix, const std::vector<StylizeResult>& favourites)
{
    if (!content)
        return makeError(Error::Kind::Usage, "there is no content clip to mix");
    Result<Side> upper = pick(mix.upper, content, samples, favourites);
    if (!upper)
        return upper.error();
    Result<Side> lower = pick(mix.lower, content, samples, favourites);
    if (!lower)
        return lower.error();
    // Every result is on the content's skeleton: one map serves them all.
    if (m_mapped != content) {
        m_mapped = content;
        m_map = io::detectJointMap(content->skeleton);
    }
    if (!m_map)
        return makeError(m_map.error().kind, "cannot mix body parts: " + m_map.error().message);
    Result<io::Clip> mixed = io::mixBodyParts(*upper->clip, *lower->clip, *m_map);
    if (!mixed)
        return mixed.error();

    const std::filesystem::path contentFile(QFile::encodeName(contentPath).toStdString());
    // resultStem with an empty source and seed 0 is "CONTENT__s0": its "CONTENT_" starts every stem.
    QString prefix = QString::fromStdString(model::resultStem(contentFile, "", 0));
    prefix.chop(3);
    StylizeResult out;
    out.style = QStringLiteral("mix: upper %1 \u00b7 lower %2").arg(resultRefName(mix.upper), resultRefName(mix.lower));
    out.seed = upper->result ? upper->result->seed : lower->result ? lower->result->seed : 0;
    out.sourceStem = QStringLiteral("mix_upper-") + sideToken(*upper) + QStringLiteral("_lower-") + sideToken(*lower);
    out.fileStem = boundedName(prefix, out.sourceStem, QStringLiteral("~"));
    out.extension = upper->result ? upper->result->extension
        : lower->result           ? lower->result->extension
                                  : QString::fromStdString(model::resultExtension(contentFile));
    const QString display = boundedName(
        QFileInfo(contentPath).completeBaseName(), QStringLiteral(" \u00b7 ") + out.style, QStringLiteral("\u2026"));
    // The viewport's label shows the file name of the clip's source: here, the mix's name.
    mixed->sourcePath = std::filesystem::path(QFile::encodeName(display).toStdString());
    out.clip = libraryClip(std::move(mixed).value(), display);
    out.clip.origin = resultOrigin(contentPath, out.style);
    return out;
}

} // namespace ms::session
