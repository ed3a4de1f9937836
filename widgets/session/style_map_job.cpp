#include "widgets/session/style_map_job.h"

#include "model/stylizer.h"
#include "model/tsne.h"

#include <QCoreApplication>
#include <QElapsedTimer>
#include <QFile>

#include <atomic>
#include <condition_variable>
#include <cstdio>
#include <functional>
#include <mutex>
#include <optional>
#include <thread>

namespace ms::session {

namespace {

std::filesystem::path toPath(const QString& s)
{
    return std::filesystem::path(QFile::encodeName(s).toStdString());
}

// The t-SNE's threads: the CLI's default, so that the studio's timings compare with its.
constexpr int kTsneThreads = 2;

// The library part of a map, kept for its folder set.
struct Library {
    QStringList inputs;
    std::vector<model::StyleMapClip> clips;
    Eigen::MatrixXf codes;
    Eigen::MatrixX2d points;
    QStringList skipped;
    int files = 0;
    double perplexity = 0, kl = 0;
    bool exact = false;
    double codeSeconds = 0, tsneSeconds = 0;
};

struct State {
    std::optional<model::Stylizer> stylizer; // the shipped unsupervised one, as `motionstyle map` uses
    std::shared_ptr<const Library> library;

    Result<const model::Stylizer*> model()
    {
        if (!stylizer) {
            Result<model::Stylizer> s = model::Stylizer::loadShipped(false, 1);
            if (!s)
                return s.error();
            stylizer.emplace(std::move(s).value());
        }
        return &*stylizer;
    }
};

Error cancelledError()
{
    return makeError(Error::Kind::Cancelled, "the style map was superseded");
}

Result<std::shared_ptr<const Library>> computeLibrary(
    State& state, const QStringList& inputs, const std::function<bool()>& stop, const model::StyleMapProgress& report)
{
    auto progress = [&](model::StyleMapStage stage, int done, int total) {
        if (stop())
            return false;
        return !report || report(stage, done, total);
    };
    QElapsedTimer timer;
    timer.start();
    std::vector<std::filesystem::path> paths;
    for (const QString& in : inputs)
        paths.push_back(toPath(in));
    Result<std::vector<std::filesystem::path>> files = model::styleMapFiles(paths);
    if (!files)
        return files.error();
    if (files->empty())
        return makeError(Error::Kind::Usage, "the folders hold no BVH, FBX or glTF clips");
    Result<const model::Stylizer*> stylizer = state.model();
    if (!stylizer)
        return stylizer.error();
    if (stop())
        return cancelledError();
    Result<model::StyleCodes> codes = model::styleCodes(**stylizer, *files, progress);
    if (!codes)
        return codes.error();
    auto lib = std::make_shared<Library>();
    lib->inputs = inputs;
    lib->files = int(files->size());
    lib->codeSeconds = double(timer.nsecsElapsed()) * 1e-9;
    for (const std::string& s : codes->skipped)
        lib->skipped << QString::fromStdString(s);
    const int n = int(codes->clips.size());
    if (n < 2)
        return makeError(Error::Kind::Usage,
            "the map needs at least 2 clips with a style code; " + std::to_string(n) + " of "
                + std::to_string(files->size()) + " had one");
    model::TsneOptions o; // the CLI's defaults
    o.perplexity = model::fittedPerplexity(n);
    o.threads = kTsneThreads;
    timer.restart();
    Result<model::TsneResult> map = model::embedStyleCodes(codes->clips, o, progress);
    if (!map)
        return map.error();
    lib->tsneSeconds = double(timer.nsecsElapsed()) * 1e-9;
    lib->clips = std::move(codes->clips);
    lib->codes = model::codeMatrix(lib->clips);
    lib->points = map->points;
    lib->perplexity = o.perplexity;
    lib->kl = map->kl;
    lib->exact = map->exact;
    return std::shared_ptr<const Library>(std::move(lib));
}

// `libraryStop`: stop the library's part; `stop`: stop the rest.
Result<std::shared_ptr<const StyleMapData>> runJob(State& state, const StyleMapRequest& r,
    const std::function<bool()>& libraryStop, const std::function<bool()>& stop, const model::StyleMapProgress& report)
{
    bool fresh = false;
    if (!state.library || state.library->inputs != r.inputs) {
        Result<std::shared_ptr<const Library>> lib = computeLibrary(state, r.inputs, libraryStop, report);
        if (!lib)
            return lib.error();
        state.library = *lib;
        fresh = true;
    }
    const Library& lib = *state.library;
    if (stop())
        return cancelledError();

    auto data = std::make_shared<StyleMapData>();
    data->inputs = lib.inputs;
    data->clips = lib.clips;
    data->points = lib.points;
    data->skipped = lib.skipped;
    data->files = lib.files;
    data->perplexity = lib.perplexity;
    data->kl = lib.kl;
    data->exact = lib.exact;
    if (fresh) {
        data->codeSeconds = lib.codeSeconds;
        data->tsneSeconds = lib.tsneSeconds;
    }
    if (r.extras.empty())
        return std::shared_ptr<const StyleMapData>(std::move(data));

    Result<const model::Stylizer*> stylizer = state.model();
    if (!stylizer)
        return stylizer.error();
    std::vector<QString> names;
    std::vector<std::vector<float>> codes;
    for (const StyleMapExtra& e : r.extras) {
        if (stop())
            return cancelledError();
        if (!e.clip)
            continue;
        Result<std::vector<float>> code = model::styleCodeOf(**stylizer, *e.clip);
        if (!code) {
            data->skipped << e.name + QStringLiteral(": ") + QString::fromStdString(code.error().message);
            continue;
        }
        names.push_back(e.name);
        codes.push_back(std::move(*code));
    }
    Eigen::MatrixXf added(int(codes.size()), lib.codes.cols());
    for (int i = 0; i < int(codes.size()); ++i)
        for (int j = 0; j < int(added.cols()); ++j)
            added(i, j) = codes[std::size_t(i)][std::size_t(j)];
    Result<Eigen::MatrixX2d> placed = model::placeOnEmbedding(lib.codes, lib.points, added, lib.perplexity);
    if (!placed)
        return placed.error();
    for (int i = 0; i < int(names.size()); ++i)
        data->extras.push_back({ names[std::size_t(i)], (*placed)(i, 0), (*placed)(i, 1) });
    return std::shared_ptr<const StyleMapData>(std::move(data));
}

} // namespace

std::string StyleMapData::csv(bool withExtras) const
{
    std::string text = model::styleMapCsv(clips, points);
    if (!withExtras)
        return text;
    char buf[64];
    for (const Extra& e : extras) {
        std::snprintf(buf, sizeof buf, ",%.6f,%.6f\n", e.x, e.y);
        text += ",," + model::csvField(e.name.toStdString()) + buf; // file and label empty
    }
    return text;
}

struct StyleMapRunner::Worker {
    std::mutex mutex;
    std::condition_variable wake;
    std::optional<std::pair<int, StyleMapRequest>> pending;
    std::optional<QStringList> latestInputs; // the newest request's folders; none after cancel()
    bool stop = false;
    std::atomic<int> latest { 0 };
    State state;
    std::thread thread;

    void loop(StyleMapRunner* runner)
    {
        for (;;) {
            std::optional<std::pair<int, StyleMapRequest>> job;
            {
                std::unique_lock lock(mutex);
                wake.wait(lock, [this] { return stop || pending; });
                if (stop)
                    return;
                job.swap(pending);
            }
            const int generation = job->first;
            if (generation != latest.load())
                continue;
            const QStringList inputs = job->second.inputs;
            auto libraryStop = [&] {
                std::lock_guard lock(mutex);
                return stop || latestInputs != inputs;
            };
            auto superseded = [&] { return generation != latest.load(); };
            auto report = [&](model::StyleMapStage stage, int done, int total) {
                if (!superseded())
                    QMetaObject::invokeMethod(
                        runner,
                        [runner, generation, stage, done, total] {
                            if (generation == runner->m_generation)
                                emit runner->progress(generation, int(stage), done, total);
                        },
                        Qt::QueuedConnection);
                return true;
            };
            Result<std::shared_ptr<const StyleMapData>> map
                = runJob(state, job->second, libraryStop, superseded, report);
            if (!superseded()) {
                auto shared = std::make_shared<Result<std::shared_ptr<const StyleMapData>>>(std::move(map));
                QMetaObject::invokeMethod(
                    runner, [runner, generation, shared] { runner->deliver(generation, std::move(*shared)); },
                    Qt::QueuedConnection);
            }
        }
    }
};

StyleMapRunner::StyleMapRunner(QObject* parent)
    : QObject(parent)
    , m_worker(std::make_unique<Worker>())
{
    m_worker->thread = std::thread([this] { m_worker->loop(this); });
}

StyleMapRunner::~StyleMapRunner()
{
    {
        std::lock_guard lock(m_worker->mutex);
        m_worker->stop = true;
        m_worker->latest = -1;
    }
    m_worker->wake.notify_all();
    m_worker->thread.join();
}

int StyleMapRunner::request(const StyleMapRequest& request)
{
    const int generation = ++m_generation;
    {
        std::lock_guard lock(m_worker->mutex);
        m_worker->latest = generation;
        m_worker->latestInputs = request.inputs;
        m_worker->pending.emplace(generation, request);
    }
    m_worker->wake.notify_all();
    if (!m_busy) {
        m_busy = true;
        emit busyChanged(true);
    }
    return generation;
}

void StyleMapRunner::cancel()
{
    ++m_generation;
    {
        std::lock_guard lock(m_worker->mutex);
        m_worker->latest = m_generation;
        m_worker->latestInputs.reset();
        m_worker->pending.reset();
    }
    if (m_busy) {
        m_busy = false;
        emit busyChanged(false);
    }
}

bool StyleMapRunner::waitForIdle(int ms)
{
    QElapsedTimer timer;
    timer.start();
    while (m_busy && timer.elapsed() < ms)
        QCoreApplication::processEvents(QEventLoop::AllEvents | QEventLoop::WaitForMoreEvents, 50);
    return !m_busy;
}

void StyleMapRunner::deliver(int generation, Result<std::shared_ptr<const StyleMapData>> map)
{
    if (generation != m_generation)
        return;
    m_busy = false;
    emit busyChanged(false);
    if (map)
        emit finished(generation, *map);
    else
        emit failed(generation, QString::fromStdString(toDisplayString(map.error())));
}

Result<std::shared_ptr<const StyleMapData>> StyleMapRunner::runNow(
    const StyleMapRequest& request, const model::StyleMapProgress& progress)
{
    State state;
    auto never = [] { return false; };
    return runJob(state, request, never, never, progress);
}

} // namespace ms::session
