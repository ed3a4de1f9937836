#pragma once
// Restyling in the studio, off the GUI thread: one worker thread (LibTorch on 1 thread, so a busy UI
// does not stall it) loads the shipped stylizers once, lazily, and runs the newest request; a request
// made while another runs supersedes it (a generation counter: stale results are discarded, queued
// ones never start). The work is what `motionstyle stylize` does (app/cli_stylize.cpp): content and
// references onto the model skeleton (model::toModelSkeleton), the results back onto the content's
// own (model::toInputSkeleton, feet locked with the clean-up), so one seed gives the CLI's result.
// Live updates (a dragged strength or mix slider) reuse the content and styles prepared for the
// previous one (model::LiveStylizer) and coalesce instead of superseding each other.
// Qt Core only: testable without a display.

#include "io/error.h"
#include "widgets/session/clip_library.h"

#include <QObject>
#include <QString>
#include <QStringList>

#include <memory>
#include <vector>

namespace ms::session {

struct StylizeRequest {
    enum class Source { Reference, Label, Prior };
    QString contentPath; // also names the results (CONTENT_STYLE_sSEED)
    std::shared_ptr<const io::Clip> content; // read from contentPath when null
    Source source = Source::Label;
    QStringList references; // clip files or folders (Reference)
    QString label; // Label: one of the supervised model's labels
    int samples = 1; // 1 to 9 in the studio
    unsigned long long seed = 1; // sample i uses seed + i
    bool sampleAll = false; // Reference: sample 0 draws from the spread too (not the mean)
    double strength = 1.0;
    bool cleanup = true;
    // Interpolation towards a second source of the same kind (WorkspaceState's StyleSettings): a
    // second reference set, a second label, or a second prior draw with its own seed.
    bool interpolate = false;
    QStringList towardsReferences;
    QString towardsLabel;
    unsigned long long towardsSeed = 2; // Prior only: the other kinds draw with `seed`
    double towardsWeight = 0.5; // 0: only the first source
};

struct StylizeResult {
    LibraryClip clip; // on the content's own skeleton; clip.path is the display name
    QString style; // "label elderly", "prior", "reference walk_happy_01"
    unsigned long long seed = 0;
    QString fileStem; // CONTENT_STYLE_sSEED, as `motionstyle stylize` names it (no extension)
    QString sourceStem; // the part of the stem after CONTENT_: "label-elderly_s5"
    QString extension; // the content's format when writable, else ".bvh"
};

// Names and stems at most this long: a result used as the content names its own results after it, so
// a chain of them would grow without end. The content's part is shortened in its middle; the style
// and seed, which tell results apart, stay whole.
inline constexpr int kMaxNameLength = 80;
// `content` + `rest` within kMaxNameLength characters: the middle of `content` becomes `mark`.
QString boundedName(const QString& content, const QString& rest, const QString& mark);

// The display name of a result: "01_01 · label elderly · seed 2".
QString resultName(const QString& contentPath, const QString& style, unsigned long long seed);
// What made a result, as LibraryClip::origin (with its seed, its colour): the content's absolute path
// and the style.
QString resultOrigin(const QString& contentPath, const QString& style);

class StylizeRunner : public QObject
{
    Q_OBJECT

public:
    explicit StylizeRunner(QObject* parent = nullptr);
    ~StylizeRunner() override; // waits for the running job to end

    // Queues `request` and returns its generation; a queued request that has not started is dropped,
    // a running one stops at its next check.
    int request(const StylizeRequest& request);
    // A live update while a strength or interpolation slider is dragged: the same results as
    // request() (updated() instead of finished()), from a prepared content and style, so that only
    // the generator and what follows it run again. A running live update is not stopped (it is
    // shown: progress while dragging); a queued request of either kind is replaced, so at most one
    // waits. Superseded by a later request() or cancel().
    int requestLive(const StylizeRequest& request);
    // Discards whatever is queued or running (its results will not be reported).
    void cancel();
    // Loads the supervised model in the background so that labelsReady() arrives early.
    void preload();
    int generation() const { return m_generation; }
    bool busy() const { return m_busy; }
    // Labels of the supervised model (empty until labelsReady()).
    QStringList labels() const { return m_labels; }
    // Blocks until the newest request is finished or failed (or `ms` passes); runs the event loop.
    bool waitForIdle(int ms = 600000);

    // Everything one job does, synchronously, on the calling thread (the command line's headless
    // screenshot and tests). `threads`: LibTorch threads for the models it loads.
    static Result<std::vector<StylizeResult>> runNow(const StylizeRequest& request, int threads = 1);

signals:
    void busyChanged(bool busy);
    // The worker began `generation` (posted from the worker: it may be superseded by the time it
    // arrives, and is then never finished()).
    void jobStarted(int generation);
    void finished(int generation, const std::vector<ms::session::StylizeResult>& results, double seconds);
    // A live update's results (requestLive()); the newest one of a drag arrives last.
    void updated(int generation, const std::vector<ms::session::StylizeResult>& results, double seconds);
    void failed(int generation, const QString& message);
    void labelsReady(const QStringList& labels);

private:
    struct Worker;
    void deliver(int generation, bool live, Result<std::vector<StylizeResult>> results, double seconds);
    int queue(const StylizeRequest& request, bool live);

    std::unique_ptr<Worker> m_worker;
    int m_generation = 0;
    int m_fullGeneration = 0; // newest request() or cancel(): live updates before it are stale
    int m_done = 0; // newest generation finished or failed
    bool m_busy = false;
    QStringList m_labels;
};

// The runner's work on the calling thread, keeping the models and what it read between calls
// (benchmarks and tests of the live path: bench_live, tst_stylize_job).
class StylizeSession
{
public:
    explicit StylizeSession(int threads = 1);
    ~StylizeSession();
    StylizeSession(const StylizeSession&) = delete;
    StylizeSession& operator=(const StylizeSession&) = delete;

    // What request() does, and what requestLive() does (the content and style prepared once for
    // the requests that differ only in strength and towardsWeight).
    Result<std::vector<StylizeResult>> run(const StylizeRequest& request);
    Result<std::vector<StylizeResult>> runLive(const StylizeRequest& request);

private:
    friend class StylizeRunner;
    struct State;
    std::unique_ptr<State> m_state;
};

} // namespace ms::session
