#include "widgets/document/stylize_job.h"

#include "io/clip_file.h"
#include "model/dataset.h"
#include "model/model_rig.h"
#include "model/style_sources.h"
#include "model/stylizer.h"
#include "widgets/document/clip_loader.h"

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
#include <mutex>
#include <optional>
#include <thread>

namespace ms::document {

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
};

Result<std::vector<StylizeResult>> runJob(
    Models& models, Cache& cache, const StylizeRequest& r, const std::function<bool()>& superseded)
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
        if (!cache.referenceSource || cache.references != r.references) {
            std::vector<std::filesystem::path> files;
            for (const QString& ref : r.references)
                files.push_back(toPath(ref));
            Result<model::NamedStyleSource> read = model::referenceSource(files, superseded);
            if (!read && read.error().kind == Error::Kind::Cancelled)
                return std::vector<StylizeResult> {};
            if (!read)
                return read.error();
            cache.referenceName = read->name;
            cache.referenceSource = std::move(read->source);
            cache.references = r.references;
        }
        source = *cache.referenceSource;
        name = cache.referenceName;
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
    const std::filesystem::path contentFile = toPath(r.contentPath);
    o.contentLabel = model::contentLabelFor(contentFile, **stylizer);
    if (o.strength < 1)
        name += "-w" + std::to_string(int(std::lround(100 * o.strength)));

    Result<std::vector<model::StylizedClip>> results = (*stylizer)->stylize(input.clip, source, o);
    if (!results)
        return makeError(results.error().kind, results.error().message, contentFile);
    const QString extension = QString::fromStdString(model::resultExtension(contentFile));
    std::vector<StylizeResult> out;
    for (model::StylizedClip& s : *results) {
        if (superseded())
            return std::vector<StylizeResult> {};
        StylizeResult res;
        res.style = QString::fromStdString(s.style);
        res.seed = s.seed;
        res.fileStem = QString::fromStdString(model::resultStem(contentFile, name, s.seed));
        res.extension = extension;
        io::Clip onContent = model::toInputSkeleton(input, s.clip, o.cleanup);
        const QString display = resultName(r.contentPath, res.style, s.seed);
        // The viewport's label shows the file name of the clip's source: here, the result's name.
        onContent.sourcePath = toPath(display);
        res.clip = libraryClip(std::move(onContent), display);
        out.push_back(std::move(res));
    }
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

QString resultName(const QString& contentPath, const QString& style, unsigned long long seed)
{
    return QStringLiteral("%1 \u00b7 %2 \u00b7 seed %3")
        .arg(QFileInfo(contentPath).completeBaseName(), style)
        .arg(seed);
}

struct StylizeRunner::Worker {
    std::mutex mutex;
    std::condition_variable wake;
    std::optional<std::pair<int, StylizeRequest>> pending;
    bool preload = false;
    bool stop = false;
    bool labelsSent = false;
    std::atomic<int> latest { 0 };
    Models models;
    Cache cache;
    std::thread thread;

    void loop(StylizeRunner* runner)
    {
        for (;;) {
            std::optional<std::pair<int, StylizeRequest>> job;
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
                const int generation = job->first;
                if (generation != latest.load())
                    continue; // superseded before it started
                QMetaObject::invokeMethod(
                    runner, [runner, generation] { emit runner->jobStarted(generation); }, Qt::QueuedConnection);
                QElapsedTimer timer;
                timer.start();
                Result<std::vector<StylizeResult>> results
                    = runJob(models, cache, job->second, [&] { return generation != latest.load(); });
                const double seconds = double(timer.nsecsElapsed()) * 1e-9;
                if (generation == latest.load()) {
                    auto shared = std::make_shared<Result<std::vector<StylizeResult>>>(std::move(results));
                    QMetaObject::invokeMethod(
                        runner,
                        [runner, generation, seconds, shared] {
                            runner->deliver(generation, std::move(*shared), seconds);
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
    }
    m_worker->wake.notify_all();
    m_worker->thread.join();
}

int StylizeRunner::request(const StylizeRequest& request)
{
    const int generation = ++m_generation;
    {
        std::lock_guard lock(m_worker->mutex);
        m_worker->latest = generation;
        m_worker->pending.emplace(generation, request);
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
    {
        std::lock_guard lock(m_worker->mutex);
        m_worker->latest = generation;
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

void StylizeRunner::deliver(int generation, Result<std::vector<StylizeResult>> results, double seconds)
{
    if (generation != m_generation)
        return; // superseded while it ran
    m_done = generation;
    m_busy = false;
    emit busyChanged(false);
    if (results)
        emit finished(generation, *results, seconds);
    else
        emit failed(generation, QString::fromStdString(toDisplayString(results.error())));
}

Result<std::vector<StylizeResult>> StylizeRunner::runNow(const StylizeRequest& request, int threads)
{
    Models models;
    models.threads = threads;
    Cache cache;
    return runJob(models, cache, request, [] { return false; });
}

} // namespace ms::document
