#pragma once
// The one place the studio turns a file into a clip: parsing, the unit guess, the drawable skeleton
// and the whole-clip analysis, all off the GUI thread, one file after another in the order asked.

#include "io/error.h"
#include "widgets/session/clip_library.h"

#include <QFutureWatcher>
#include <QObject>
#include <QString>

#include <deque>
#include <optional>

namespace ms::session {

// Reads any supported clip file (io::readClip) and analyses it. Runs on any thread. The error's
// display string names file:line:col.
Result<LibraryClip> loadClip(const QString& path);
// A clip already in memory (a stylized result) as the library holds it: geometry, unit, analysis.
LibraryClip libraryClip(io::Clip clip, const QString& path);

// "31 joints, 2752 frames at 120 fps, CMU units" for lists and status messages.
QString clipSummary(const io::Clip& clip, const QString& unitName);

class ClipLoader : public QObject
{
    Q_OBJECT

public:
    explicit ClipLoader(QObject* parent = nullptr);
    ~ClipLoader() override;

    // Queues `path`; `cell` (-1: the caller's choice) travels with the result. `batch` groups files
    // dropped or opened together.
    void load(const QString& path, int cell, int batch);
    // Files queued or being read.
    int pending() const { return int(m_queue.size()) + (m_running ? 1 : 0); }
    // Blocks (running the event loop is not needed) until every queued file is done; for the
    // command line's --screenshot and for tests that need a loaded state without a window.
    void waitForAll();

signals:
    // A file starts loading: its size, for the progress shown on big files.
    void started(const QString& path, qint64 bytes);
    void loaded(const ms::session::LibraryClip& clip, int cell, int batch);
    void failed(const QString& path, const QString& message, int cell, int batch);
    // Nothing left to load.
    void idle();

private:
    struct Job {
        QString path;
        int cell = -1;
        int batch = 0;
    };
    struct Outcome {
        std::optional<LibraryClip> clip;
        QString error;
    };
    void startNext();
    void onFinished();

    std::deque<Job> m_queue;
    std::optional<Job> m_running;
    QFutureWatcher<Outcome> m_watcher;
};

} // namespace ms::session
