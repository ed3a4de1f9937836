#include "widgets/session/workspace_stylizer.h"

#include "widgets/session/clip_loader.h"
#include "widgets/session/workspace.h"

#include <QFile>

#include <algorithm>

namespace ms::session {

WorkspaceStylizer::WorkspaceStylizer(StylizeRunner* runner, QObject* parent)
    : QObject(parent)
    , m_runner(runner)
{
    connect(m_runner, &StylizeRunner::finished, this, &WorkspaceStylizer::onFinished);
    connect(m_runner, &StylizeRunner::failed, this, &WorkspaceStylizer::onFailed);
}

StylizeRequest WorkspaceStylizer::requestFor(const StyleSettings& style, const QString& contentPath,
    std::shared_ptr<const io::Clip> content, unsigned long long seed, int samples, bool sampleAll)
{
    StylizeRequest r;
    r.contentPath = contentPath;
    r.content = std::move(content);
    switch (style.source) {
    case StyleSettings::Source::Reference: r.source = StylizeRequest::Source::Reference; break;
    case StyleSettings::Source::Label: r.source = StylizeRequest::Source::Label; break;
    case StyleSettings::Source::Prior: r.source = StylizeRequest::Source::Prior; break;
    }
    r.references = style.references;
    r.label = style.label;
    r.samples = samples;
    r.seed = seed;
    r.sampleAll = sampleAll;
    r.strength = style.strength;
    r.cleanup = style.cleanup;
    r.interpolate = style.interpolate;
    if (style.interpolate) {
        r.towardsReferences = style.towardsReferences;
        r.towardsLabel = style.towardsLabel;
        r.towardsSeed = style.towardsSeed;
        r.towardsWeight = style.towardsWeight;
    }
    return r;
}

// Everything that makes one result; samples and seed of the style do not (the seed is the sample's).
QString WorkspaceStylizer::keyOf(const QString& contentPath, const StyleSettings& s, unsigned long long seed, bool draw)
{
    const QChar sep(0x1f);
    QStringList parts { contentPath, QString::number(int(s.source)), s.references.join(sep), s.label,
        QString::number(s.strength, 'g', 17), QString::number(int(s.cleanup)), QString::number(int(s.interpolate)) };
    if (s.interpolate)
        parts << s.towardsReferences.join(sep) << s.towardsLabel << QString::number(s.towardsSeed)
              << QString::number(s.towardsWeight, 'g', 17);
    parts << QString::number(seed) << QString::number(int(draw));
    return parts.join(QChar(0x1e));
}

void WorkspaceStylizer::run(
    const WorkspaceState& given, const QString& contentPath, std::shared_ptr<const io::Clip> content)
{
    WorkspaceState state = given;
    fitSeeds(state);
    std::vector<Item> samples, favourites;
    const bool reference = state.style.source == StyleSettings::Source::Reference;
    for (int i = 0; i < int(state.seeds.size()); ++i) {
        Item it { state.style, state.seeds[std::size_t(i)],
            reference && drawsFromSpread(state.style, i, state.sampleAll[std::size_t(i)]), {} };
        it.key = keyOf(contentPath, it.style, it.seed, it.draw);
        samples.push_back(std::move(it));
    }
    for (const Favourite& f : state.favourites) {
        Item it { f.style, f.seed, f.style.source == StyleSettings::Source::Reference && f.sampleAll, {} };
        it.key = keyOf(contentPath, it.style, it.seed, it.draw);
        favourites.push_back(std::move(it));
    }
    const auto sameKeys = [](const std::vector<Item>& a, const std::vector<Item>& b) {
        return std::equal(
            a.begin(), a.end(), b.begin(), b.end(), [](const Item& x, const Item& y) { return x.key == y.key; });
    };
    if (busy() && content == m_content && sameKeys(samples, m_sampleItems) && sameKeys(favourites, m_favouriteItems))
        return; // already on its way
    cancel();
    m_contentPath = contentPath;
    m_content = std::move(content);
    m_seconds = 0;
    m_requests = m_samples = 0;
    m_sampleItems = std::move(samples);
    m_favouriteItems = std::move(favourites);

    // A fresh set (every sample missing, seeds seed + i, the mean for sample 0): one request.
    bool fresh = true;
    for (std::size_t i = 0; i < m_sampleItems.size(); ++i)
        fresh = fresh && !m_kept.count(m_sampleItems[i].key) && m_sampleItems[i].seed == state.style.seed + i
            && !state.sampleAll[i];
    std::vector<QString> queued;
    if (fresh) {
        Pending p { requestFor(state.style, contentPath, m_content, state.style.seed, int(m_sampleItems.size()), false),
            {} };
        for (const Item& it : m_sampleItems)
            p.keys.push_back(it.key);
        queued = p.keys;
        m_queue.push_back(std::move(p));
    }
    auto single = [&](const Item& it) {
        if (m_kept.count(it.key) || std::find(queued.begin(), queued.end(), it.key) != queued.end())
            return;
        queued.push_back(it.key);
        m_queue.push_back({ requestFor(it.style, contentPath, m_content, it.seed, 1, it.draw), { it.key } });
    };
    for (const Item& it : m_sampleItems)
        single(it);
    for (const Item& it : m_favouriteItems)
        single(it);
    m_requests = int(m_queue.size());
    m_samples = int(queued.size());
    if (m_queue.empty()) {
        deliver();
        return;
    }
    setBusy(true);
    next();
}

void WorkspaceStylizer::cancel()
{
    m_queue.clear();
    if (m_running >= 0) {
        m_running = -1;
        m_runner->cancel();
    }
    setBusy(false);
}

void WorkspaceStylizer::next()
{
    if (m_queue.empty()) {
        m_running = -1;
        deliver();
        return;
    }
    m_current = std::move(m_queue.front());
    m_queue.pop_front();
    m_running = m_runner->request(m_current.request);
}

void WorkspaceStylizer::onFinished(int generation, const std::vector<StylizeResult>& results, double seconds)
{
    if (generation != m_running)
        return; // another requester's, or superseded
    m_seconds += seconds;
    for (std::size_t i = 0; i < results.size() && i < m_current.keys.size(); ++i)
        keep(m_current.keys[i], results[i]);
    next();
}

void WorkspaceStylizer::onFailed(int generation, const QString& message)
{
    if (generation != m_running)
        return;
    m_queue.clear();
    m_running = -1;
    setBusy(false);
    emit failed(message);
}

void WorkspaceStylizer::keep(const QString& key, StylizeResult result)
{
    if (!m_kept.count(key))
        m_keptOrder.push_back(key);
    m_kept[key] = std::move(result);
}

void WorkspaceStylizer::deliver()
{
    WorkspaceResults out;
    std::vector<QString> used;
    for (const Item& it : m_sampleItems) {
        if (const auto kept = m_kept.find(it.key); kept != m_kept.end())
            out.samples.push_back(kept->second);
        used.push_back(it.key);
    }
    for (const Item& it : m_favouriteItems) {
        const auto kept = m_kept.find(it.key);
        if (kept == m_kept.end())
            continue;
        StylizeResult r = kept->second;
        // Its own clip object (the library holds each once) with a name that says it is kept.
        const QString name = QStringLiteral("\u2605 ") + r.clip.path;
        io::Clip clip = *r.clip.clip;
        clip.sourcePath = std::filesystem::path(QFile::encodeName(name).toStdString());
        const QString origin = r.clip.origin; // the sample's colour too
        const unsigned long long seed = r.clip.seed;
        r.clip = libraryClip(std::move(clip), name);
        r.clip.origin = origin;
        r.clip.seed = seed;
        out.favourites.push_back(std::move(r));
        used.push_back(it.key);
    }
    // Forget the oldest results no longer shown.
    for (auto it = m_keptOrder.begin(); m_keptOrder.size() > kKeptResults + used.size() && it != m_keptOrder.end();) {
        if (std::find(used.begin(), used.end(), *it) == used.end()) {
            m_kept.erase(*it);
            it = m_keptOrder.erase(it);
        } else {
            ++it;
        }
    }
    setBusy(false);
    emit finished(out, m_seconds);
}

void WorkspaceStylizer::setBusy(bool busy)
{
    if (busy == m_busy)
        return;
    m_busy = busy;
    emit busyChanged(busy);
}

} // namespace ms::session
