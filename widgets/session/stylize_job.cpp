#include "widgets/session/stylize_job.h"

#include "io/clip_file.h"
#include "model/dataset.h"
#include "model/live_stylizer.h"
#include "model/model_rig.h"
#include "model/style_sources.h"
#include "model/stylizer.h"
#include "widgets/session/clip_loader.h"

#include <QCoreApplication>
#include <QElapsedTimer>
#include <QFile>
#include <QFileInfo>
#include <QThread>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <functional>
#include <limits>
#include <mutex>
#include <optional>
#include <thread>

namespace ms::session {

namespace {

std::filesystem::path toPath(const QString& s)
{
    return std::filesystem::path(QFile::encodeName(s).toStdString());
}

// The models, loaded once each, on the thread that first needs them.
struct Models {
    int threads = 1;
    std::optional<model::Stylizer> supervised, unsupervised;

    Result<const model::Stylizer*> get(bool wantSupervised)
    {
        std::optional<model::Stylizer>& slot = wantSupervised ? supervised : unsupervised;
        if (!slot) {
            Result<model::Stylizer> s = model::Stylizer::loadShipped(wantSupervised, threads);
            if (!s)
                return s.error();
            slot.emplace(std::move(s).value());
        }
        return &*slot;
    }
};

// What the last job read, so that a new seed or label does not read and retarget again.
struct Cache {
    std::shared_ptr<const io::Clip> content;
    QString contentPath;
    std::optional<model::ModelInput> input;
    QStringList references;
    std::optional<model::StyleSource> referenceSource;
    std::string referenceName;
    QStringList towardsReferences; // the same for the second source of an interpolation
    std::optional<model::StyleSource> towardsSource;
    std::string towardsName;
    // The live path's prepared content and styles, for the request `liveKey` (but its weights).
    std::optional<model::LiveStylizer> live;
    std::optional<StylizeRequest> liveKey;
};

// Whether two requests differ at most in their strength and interpolation weight.
bool sameBesidesWeights(const StylizeRequest& a, const StylizeRequest& b)
{
    return a.contentPath == b.contentPath && a.content == b.content && a.source == b.source
        && a.references == b.references && a.label == b.label && a.samples == b.samples && a.seed == b.seed
        && a.cleanup == b.cleanup && a.interpolate == b.interpolate && a.towardsReferences == b.towardsReferences
        && a.towardsLabel == b.towardsLabel && a.towardsSeed == b.towardsSeed;
}

// Reference clips read once while the list stays the same (false: cancelled).
Result<bool> readReferences(const QStringList& references, QStringList& cachedList,
    std::optional<model::StyleSource>& cachedSource, std::string& cachedName, const std::function<bool()>& superseded)
{
    if (cachedSource && cachedList == references)
        return true;
    std::vector<std::filesystem::path> files;
    for (const QString& ref : references)
        files.push_back(toPath(ref));
    Result<model::NamedStyleSource> read = model::referenceSource(files, superseded);
    if (!read && read.error().kind == Error::Kind::Cancelled)
        return false;
    if (!read)
        return read.error();
    cachedName = read->name;
    cachedSource = std::move(read->source);
    cachedList = references;
    return true;
}

Result<std::vector<StylizeResult>> runJob(
    Models& models, Cache& cache, const StylizeRequest& r, const std::function<bool()>& superseded, bool live)
{
    using Kind = StylizeRequest::Source;
    // The content, on the model skeleton.
    std::shared_ptr<const io::Clip> content = r.content;
    if (!content) {
        if (cache.content && cache.contentPath == r.contentPath) {
            content = cache.content;
        } else {
            Result<io::Clip> read = io::readClip(toPath(r.contentPath));
            if (!read)
                return read.error();
            content = std::make_shared<const io::Clip>(std::move(read).value());
        }
    }
    if (cache.content != content || !cache.input) {
        Result<model::ModelInput> input = model::toModelSkeleton(*content);
        if (!input)
            return makeError(input.error().kind, input.error().message, toPath(r.contentPath));
        cache.content = content;
        cache.contentPath = r.contentPath;
        cache.input = std::move(input).value();
    }
    const model::ModelInput& input = *cache.input;
    if (superseded())
        return std::vector<StylizeResult> {};

    // The style source, named as the command line names it.
    model::StyleSource source;
    std::string name;
    if (r.source == Kind::Label) {
        model::NamedStyleSource s = model::labelSource(r.label.toStdString());
        source = std::move(s.source);
        name = s.name;
    } else if (r.source == Kind::Prior) {
        model::NamedStyleSource s = model::priorSource();
        source = std::move(s.source);
        name = s.name;
    } else {
        if (r.references.isEmpty())
            return makeError(Error::Kind::Usage, "drop a reference clip on the reference slot");
        Result<bool> read
            = readReferences(r.references, cache.references, cache.referenceSource, cache.referenceName, superseded);
        if (!read)
            return read.error();
        if (!*read)
            return std::vector<StylizeResult> {};
        source = *cache.referenceSource;
        name = cache.referenceName;
    }
    // The second source of an interpolation, of the same kind (`motionstyle stylize --towards`).
    std::optional<model::StyleSource> towards;
    if (r.interpolate) {
        std::string towardsName;
        if (r.source == Kind::Label) {
            if (r.towardsLabel.isEmpty())
                return makeError(Error::Kind::Usage, "choose a second label to interpolate towards");
            model::NamedStyleSource s = model::labelSource(r.towardsLabel.toStdString());
            towards = std::move(s.source);
            towardsName = s.name;
        } else if (r.source == Kind::Prior) {
            model::NamedStyleSource s = model::priorSource();
            towards = std::move(s.source);
            towardsName = s.name;
        } else {
            if (r.towardsReferences.isEmpty())
                return makeError(Error::Kind::Usage, "drop a second reference clip on the 'towards' slot");
            Result<bool> read = readReferences(
                r.towardsReferences, cache.towardsReferences, cache.towardsSource, cache.towardsName, superseded);
            if (!read)
                return read.error();
            if (!*read)
                return std::vector<StylizeResult> {};
            towards = *cache.towardsSource;
            towardsName = cache.towardsName;
        }
        name += "-to-" + towardsName + "-"
            + std::to_string(int(std::lround(100 * std::clamp(r.towardsWeight, 0.0, 1.0))));
    }

    // The model: supervised for a label, unsupervised otherwise (the command line's default).
    Result<const model::Stylizer*> stylizer = models.get(r.source == Kind::Label);
    if (!stylizer)
        return stylizer.error();
    if (superseded())
        return std::vector<StylizeResult> {};

    model::StylizeOptions o;
    o.samples = std::clamp(r.samples, 1, 64);
    o.seed = r.seed;
    o.sampleAll = r.sampleAll;
    o.strength = std::clamp(r.strength, 0.0, 1.0);
    o.cleanup = r.cleanup;
    if (towards) {
        o.towards = std::move(towards);
        o.towardsWeight = std::clamp(r.towardsWeight, 0.0, 1.0);
        if (r.source == Kind::Prior)
            o.towardsSeed = r.towardsSeed;
    }
    const std::filesystem::path contentFile = toPath(r.contentPath);
    o.contentLabel = model::contentLabelFor(contentFile, **stylizer);
    if (o.strength < 1)
        name += "-w" + std::to_string(int(std::lround(100 * o.strength)));

    Result<std::vector<model::StylizedClip>> results = std::vector<model::StylizedClip> {};
    if (live) {
        // Prepared once for everything but the two weights (the request names the model too).
        if (!cache.live || !cache.liveKey || !sameBesidesWeights(*cache.liveKey, r)) {
            cache.live.reset();
            cache.liveKey.reset();
            Result<model::LiveStylizer> prepared = model::LiveStylizer::prepare(**stylizer, input.clip, source, o);
            if (!prepared)
                return makeError(prepared.error().kind, prepared.error().message, contentFile);
            cache.live.emplace(std::move(prepared).value());
            cache.liveKey = r;
        }
        if (superseded())
            return std::vector<StylizeResult> {};
        results = cache.live->update(o.strength, o.towardsWeight);
    } else {
        results = (*stylizer)->stylize(input.clip, source, o);
    }
    if (!results)
        return makeError(results.error().kind, results.error().message, contentFile);
    const QString extension = QString::fromStdString(model::resultExtension(contentFile));
    // Each result back on the content's skeleton and analysed for the views, two at a time.
    std::vector<StylizeResult> out(results->size());
    std::atomic<std::size_t> next { 0 };
    auto work = [&] {
        for (std::size_t i = next++; i < out.size(); i = next++) {
            if (superseded())
                return;
            const model::StylizedClip& s = (*results)[i];
            StylizeResult& res = out[i];
            res.style = QString::fromStdString(s.style);
            res.seed = s.seed;
            // resultStem with an empty source and seed 0 is "CONTENT__s0": its "CONTENT_" starts every stem.
            const QString full = QString::fromStdString(model::resultStem(contentFile, name, s.seed));
            const QString prefix = QString::fromStdString(model::resultStem(contentFile, "", 0)).chopped(3);
            res.sourceStem = full.mid(prefix.size());
            res.fileStem = boundedName(prefix, res.sourceStem, QStringLiteral("~"));
            res.extension = extension;
            io::Clip onContent = model::toInputSkeleton(input, s.clip, o.cleanup);
            const QString display = resultName(r.contentPath, res.style, s.seed);
            // The viewport's label shows the file name of the clip's source: here, the result's name.
            onContent.sourcePath = toPath(display);
            res.clip = libraryClip(std::move(onContent), display);
            res.clip.origin = resultOrigin(r.contentPath, res.style);
            res.clip.seed = s.seed;
        }
    };
    if (out.size() > 1) {
        std::thread helper(work);
        work();
        helper.join();
    } else {
        work();
    }
    if (superseded())
        return std::vector<StylizeResult> {};
    return out;
}

QStringList toQStringList(const std::vector<std::string>& v)
{
    QStringList out;
    for (const std::string& s : v)
        out << QString::fromStdString(s);
    return out;
}

} // namespace

QString boundedName(const QString& content, const QString& rest, const QString& mark)
{
    const int room = kMaxNameLength - int(rest.size());
    if (content.size() + rest.size() <= kMaxNameLength || room <= mark.size() + 1)
        return content + rest;
    const int keep = room - int(mark.size()), head = (keep + 1) / 2;
    return content.left(head) + mark + content.right(keep - head) + rest;
}

QString resultName(const QString& contentPath, const QString& style, unsigned long long seed)
{
    return boundedName(QFileInfo(contentPath).completeBaseName(),
        QStringLiteral(" \u00b7 %1 \u00b7 seed %2").arg(style).arg(seed), QStringLiteral("\u2026"));
}

QString resultOrigin(const QString& contentPath, const QString& style)
{
    return QFileInfo(contentPath).absoluteFilePath() + QStringLiteral(" \u00b7 ") + style;
}

struct StylizeSession::State {
    Models models;
    Cache cache;
};

StylizeSession::StylizeSession(int threads)
    : m_state(std::make_unique<State>())
{
    m_state->models.threads = threads;
}

StylizeSession::~StylizeSession() = default;

Result<std::vector<StylizeResult>> StylizeSession::run(const StylizeRequest& request)
{
    return runJob(
        m_state->models, m_state->cache, request, [] { return false; }, false);
}

Result<std::vector<StylizeResult>> StylizeSession::runLive(const StylizeRequest& request)
{
    return runJob(
        m_state->models, m_state->cache, request, [] { return false; }, true);
}

struct StylizeRunner::Worker {
    struct Job {
        int generation = 0;
        StylizeRequest request;
        bool live = false;
    };
    std::mutex mutex;
    std::condition_variable wake;
    std::optional<Job> pending;
    bool preload = false;
    bool stop = false;
    bool labelsSent = false;
    std::atomic<int> latest { 0 }; // the newest request of either kind
    std::atomic<int> latestFull { 0 }; // the newest request() or cancel()
    StylizeSession::State state;
    Models& models = state.models;
    Cache& cache = state.cache;
    std::thread thread;

    void loop(StylizeRunner* runner)
    {
        for (;;) {
            std::optional<Job> job;
            bool load = false;
            {
                std::unique_lock lock(mutex);
                wake.wait(lock, [this] { return stop || pending || preload; });
                if (stop)
                    return;
                job.swap(pending);
                load = preload;
                preload = false;
            }
            if (load && !job) {
                Result<const model::Stylizer*> s = models.get(true);
                if (!s)
                    QMetaObject::invokeMethod(
                        runner,
                        [runner, message = QString::fromStdString(toDisplayString(s.error()))] {
                            emit runner->failed(0, message);
                        },
                        Qt::QueuedConnection);
            }
            if (job) {
                const int generation = job->generation;
                const bool live = job->live;
                // A full job gives way to any newer request; a live one only to a newer full one
                // (a drag's newer values wait for it, so that the drag shows progress).
                auto superseded = [&] { return live ? latestFull.load() > generation : generation != latest.load(); };
                if (superseded())
                    continue; // before it started
                QMetaObject::invokeMethod(
                    runner, [runner, generation] { emit runner->jobStarted(generation); }, Qt::QueuedConnection);
                QElapsedTimer timer;
                timer.start();
                Result<std::vector<StylizeResult>> results = runJob(models, cache, job->request, superseded, live);
                const double seconds = double(timer.nsecsElapsed()) * 1e-9;
                if (!superseded()) {
                    auto shared = std::make_shared<Result<std::vector<StylizeResult>>>(std::move(results));
                    QMetaObject::invokeMethod(
                        runner,
                        [runner, generation, live, seconds, shared] {
                            runner->deliver(generation, live, std::move(*shared), seconds);
                        },
                        Qt::QueuedConnection);
                }
            }
            if (!labelsSent && models.supervised) {
                labelsSent = true;
                QMetaObject::invokeMethod(
                    runner,
                    [runner, labels = toQStringList(models.supervised->labels())] {
                        runner->m_labels = labels;
                        emit runner->labelsReady(labels);
                    },
                    Qt::QueuedConnection);
            }
        }
    }
};

StylizeRunner::StylizeRunner(QObject* parent)
    : QObject(parent)
    , m_worker(std::make_unique<Worker>())
{
    m_worker->thread = std::thread([this] { m_worker->loop(this); });
}

StylizeRunner::~StylizeRunner()
{
    {
        std::lock_guard lock(m_worker->mutex);
        m_worker->stop = true;
        m_worker->latest = -1; // the running job stops at its next check
        m_worker->latestFull = std::numeric_limits<int>::max();
    }
    m_worker->wake.notify_all();
    m_worker->thread.join();
}

int StylizeRunner::request(const StylizeRequest& request)
{
    return queue(request, false);
}

int StylizeRunner::requestLive(const StylizeRequest& request)
{
    return queue(request, true);
}

int StylizeRunner::queue(const StylizeRequest& request, bool live)
{
    const int generation = ++m_generation;
    if (!live)
        m_fullGeneration = generation;
    {
        std::lock_guard lock(m_worker->mutex);
        m_worker->latest = generation;
        if (!live)
            m_worker->latestFull = generation;
        m_worker->pending = Worker::Job { generation, request, live };
    }
    m_worker->wake.notify_all();
    if (!m_busy) {
        m_busy = true;
        emit busyChanged(true);
    }
    return generation;
}

void StylizeRunner::cancel()
{
    const int generation = ++m_generation;
    m_fullGeneration = generation;
    {
        std::lock_guard lock(m_worker->mutex);
        m_worker->latest = generation;
        m_worker->latestFull = generation;
        m_worker->pending.reset();
    }
    m_done = generation;
    if (m_busy) {
        m_busy = false;
        emit busyChanged(false);
    }
}

void StylizeRunner::preload()
{
    {
        std::lock_guard lock(m_worker->mutex);
        m_worker->preload = true;
    }
    m_worker->wake.notify_all();
}

bool StylizeRunner::waitForIdle(int ms)
{
    QElapsedTimer timer;
    timer.start();
    while (m_busy && timer.elapsed() < ms)
        QCoreApplication::processEvents(QEventLoop::AllEvents | QEventLoop::WaitForMoreEvents, 50);
    return !m_busy;
}

void StylizeRunner::deliver(int generation, bool live, Result<std::vector<StylizeResult>> results, double seconds)
{
    // Superseded while it ran: a full job by any newer request, a live one by a newer full one.
    if (live ? generation < m_fullGeneration : generation != m_generation)
        return;
    if (generation == m_generation) {
        m_done = generation;
        m_busy = false;
        emit busyChanged(false);
    }
    if (!results)
        emit failed(generation, QString::fromStdString(toDisplayString(results.error())));
    else if (live)
        emit updated(generation, *results, seconds);
    else
        emit finished(generation, *results, seconds);
}

Result<std::vector<StylizeResult>> StylizeRunner::runNow(const StylizeRequest& request, int threads)
{
    StylizeSession session(threads);
    return session.run(request);
}

} // namespace ms::session
