#pragma once
// The studio's style map, off the GUI thread: one worker thread (LibTorch on 1 thread, the t-SNE on
// 2) loads the shipped unsupervised stylizer once, lazily, and computes what `motionstyle map` does
// (model/style_map.h: the same files, codes and t-SNE, so the same folder gives the CLI's CSV) for
// the newest request. Extra clips (the current results, on the content's skeleton) are encoded on
// the model skeleton and placed on the library's map without moving it (model::placeOnEmbedding):
// the library's map is kept per folder set, so new results cost their codes only, and the layout
// the user is looking at does not jump with every restyle.
//
// A newer request supersedes the running one: queued ones never start; a running one stops at its
// next check, except that the library part of a request for the same folders runs on (its map is
// what the newer request needs). Qt Core only: testable without a display.

#include "io/clip.h"
#include "io/error.h"
#include "model/style_map.h"

#include <QObject>
#include <QString>
#include <QStringList>

#include <memory>
#include <vector>

namespace ms::session {

// A clip to mark on the map, not part of its library.
struct StyleMapExtra {
    QString name; // shown beside it ("walk · reference happy_01 · seed 1")
    std::shared_ptr<const io::Clip> clip; // any mappable skeleton
};

struct StyleMapRequest {
    QStringList inputs; // folders (searched recursively) or clip files
    std::vector<StyleMapExtra> extras;
};

struct StyleMapData {
    QStringList inputs;
    std::vector<model::StyleMapClip> clips; // the library's clips with a code, sorted by file
    Eigen::MatrixX2d points; // clips.size() x 2
    struct Extra {
        QString name;
        double x = 0, y = 0;
    };
    std::vector<Extra> extras; // in the request's order; an extra without a code is left out
    QStringList skipped; // "file: reason", library clips and extras
    int files = 0; // clip files found
    double perplexity = 0, kl = 0;
    bool exact = false;
    double codeSeconds = 0, tsneSeconds = 0; // of the library's map (0 when it came from the cache)

    // The CLI's map CSV ("file,name,label,x,y"); with `extras`, the extras follow the library's rows
    // with an empty file field and their names.
    std::string csv(bool extras = true) const;
};

class StyleMapRunner : public QObject
{
    Q_OBJECT

public:
    explicit StyleMapRunner(QObject* parent = nullptr);
    ~StyleMapRunner() override; // stops and waits for the running job

    // Queues `request` and returns its generation; a queued request that has not started is dropped.
    int request(const StyleMapRequest& request);
    // Discards whatever is queued or running.
    void cancel();
    int generation() const { return m_generation; }
    bool busy() const { return m_busy; }
    // Blocks until the newest request is finished or failed (or `ms` passes); runs the event loop.
    bool waitForIdle(int ms = 600000);

    // Everything one job does, synchronously, on the calling thread (the headless screenshot).
    // `progress` as in model/style_map.h.
    static Result<std::shared_ptr<const StyleMapData>> runNow(
        const StyleMapRequest& request, const model::StyleMapProgress& progress = {});

signals:
    void busyChanged(bool busy);
    // From the running job: stage 0 = style codes (clips), 1 = t-SNE (iterations).
    void progress(int generation, int stage, int done, int total);
    void finished(int generation, std::shared_ptr<const ms::session::StyleMapData> map);
    void failed(int generation, const QString& message);

private:
    struct Worker;
    void deliver(int generation, Result<std::shared_ptr<const StyleMapData>> map);

    std::unique_ptr<Worker> m_worker;
    int m_generation = 0;
    bool m_busy = false;
};

} // namespace ms::session
