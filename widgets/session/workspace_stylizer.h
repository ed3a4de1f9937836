#pragma once
// What a WorkspaceState shows, computed through a StylizeRunner: one result per sample (its own seed;
// re-rolled reference samples drawn from the spread) and one per favourite. Results are kept by what
// made them (content, style, seed, draw), so a re-roll runs only that sample, a favourite is not
// recomputed when the style changes, and undo shows the earlier results at once. A fresh set of
// samples is one request; anything else is one single-sample request per missing result, run one
// after another. Qt Core only.

#include "widgets/session/stylize_job.h"
#include "widgets/session/workspace_state.h"

#include <QObject>
#include <QString>

#include <deque>
#include <map>
#include <memory>
#include <vector>

namespace ms::session {

struct WorkspaceResults {
    std::vector<StylizeResult> samples; // one per sample of the state
    std::vector<StylizeResult> favourites; // one per favourite, named "★ ..."
};

class WorkspaceStylizer : public QObject
{
    Q_OBJECT

public:
    // Results kept beyond those shown (for undo and for switching back).
    static constexpr std::size_t kKeptResults = 64;

    explicit WorkspaceStylizer(StylizeRunner* runner, QObject* parent = nullptr);

    // Computes what `state` shows for the content `content` read from `contentPath`; a run still
    // going is superseded. Emits finished() (at once when everything is kept) or failed().
    void run(const WorkspaceState& state, const QString& contentPath, std::shared_ptr<const io::Clip> content);
    void cancel();
    bool busy() const { return !m_queue.empty() || m_running >= 0; }
    // Stylize requests and samples the last run() needed (0: everything was kept).
    int requestsOfLastRun() const { return m_requests; }
    int samplesOfLastRun() const { return m_samples; }

    // The request for `samples` results of `style` from `seed` (reference styles: sampleAll draws
    // sample 0 from the spread too).
    static StylizeRequest requestFor(const StyleSettings& style, const QString& contentPath,
        std::shared_ptr<const io::Clip> content, unsigned long long seed, int samples, bool sampleAll);

signals:
    void finished(const ms::session::WorkspaceResults& results, double seconds);
    void failed(const QString& message);
    void busyChanged(bool busy);

private:
    struct Item {
        StyleSettings style;
        unsigned long long seed = 0;
        bool draw = false; // drawn from the spread (reference styles)
        QString key;
    };
    struct Pending {
        StylizeRequest request;
        std::vector<QString> keys; // of its results, in order
    };
    static QString keyOf(const QString& contentPath, const StyleSettings& style, unsigned long long seed, bool draw);
    void next();
    void onFinished(int generation, const std::vector<StylizeResult>& results, double seconds);
    void onFailed(int generation, const QString& message);
    void deliver();
    void keep(const QString& key, StylizeResult result);
    void setBusy(bool busy);

    StylizeRunner* m_runner = nullptr;
    std::map<QString, StylizeResult> m_kept;
    std::deque<QString> m_keptOrder; // oldest first
    std::vector<Item> m_sampleItems, m_favouriteItems;
    QString m_contentPath;
    std::shared_ptr<const io::Clip> m_content;
    std::deque<Pending> m_queue;
    Pending m_current;
    int m_running = -1; // the runner's generation of m_current
    double m_seconds = 0;
    int m_requests = 0, m_samples = 0;
    bool m_busy = false;
};

} // namespace ms::session
