#pragma once
// The studio's main window: a SceneView in the middle, a clip list dock, a frame slider under the
// view, File menu with recent files, drag and drop of clip files, errors in a non-modal bar.

#include "io/clip.h"

#include <QMainWindow>
#include <QStringList>

#include <memory>
#include <vector>

class QLabel;
class QListWidget;
class QMenu;
class QMimeData;
class QSlider;

namespace ms::render {
class SceneView;
}

namespace ms::widgets {

class MessageBar;

class MainWindow : public QMainWindow
{
    Q_OBJECT

public:
    explicit MainWindow(QWidget* parent = nullptr);
    ~MainWindow() override;

    // Loads one clip and adds it to the view and the list. On failure the reader's message
    // (file:line:col: ...) goes to the status bar and the message bar, and the open clips stay.
    bool openFile(const QString& path);
    // Opens each file in turn; returns how many loaded.
    int openFiles(const QStringList& paths);

    render::SceneView* sceneView() const { return m_view; }
    int clipCount() const { return int(m_clips.size()); }
    QStringList clipPaths() const;
    // The last load error as shown to the user; empty after a successful load.
    QString lastError() const { return m_lastError; }

    void setFrame(int frame);
    int frame() const;

    static constexpr int kMaxRecentFiles = 10;
    QStringList recentFiles() const;

signals:
    void clipLoaded(const QString& path);
    void loadFailed(const QString& message);

protected:
    void dragEnterEvent(QDragEnterEvent* event) override;
    void dragMoveEvent(QDragMoveEvent* event) override;
    void dropEvent(QDropEvent* event) override;

private:
    void onOpenTriggered();
    void onFrameChanged(int frame);
    void addRecentFile(const QString& path);
    void rebuildRecentMenu();
    void updateFrameRange();
    static QStringList localFiles(const QMimeData* mime);

    struct LoadedClip {
        QString path;
        std::shared_ptr<const io::Clip> clip;
    };

    render::SceneView* m_view = nullptr;
    MessageBar* m_messageBar = nullptr;
    QListWidget* m_clipList = nullptr;
    QSlider* m_frameSlider = nullptr;
    QLabel* m_frameLabel = nullptr;
    QMenu* m_recentMenu = nullptr;
    std::vector<LoadedClip> m_clips;
    QString m_lastError;
};

} // namespace ms::widgets
