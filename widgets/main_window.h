#pragma once
// The studio's main window: a grid of 1 to 9 viewports (one SceneView) over a timeline, a clip
// library dock (drag a clip onto a viewport) and a clip properties dock, menus with recent files,
// settings kept between runs (QSettings), drag and drop of clip files from a file manager, errors in
// a non-modal bar and the status bar.

#include "io/clip.h"

#include <QColor>
#include <QMainWindow>
#include <QStringList>

#include <memory>
#include <vector>

class QAction;
class QLabel;
class QListWidget;
class QMenu;
class QMimeData;

namespace ms::render {
class SceneView;
}

namespace ms::widgets {

class ClipLibrary;
class MessageBar;
class Timeline;

class MainWindow : public QMainWindow
{
    Q_OBJECT

public:
    // MIME type of a clip dragged from the library: the library row as text.
    static constexpr const char* kClipMimeType = "application/x-motionstyle-clip";

    explicit MainWindow(QWidget* parent = nullptr);
    ~MainWindow() override;

    // Loads one clip into the library and shows it in viewport `cell` (-1: the active one). On failure
    // the reader's message (file:line:col: ...) goes to the status bar and the message bar, and
    // everything already open stays.
    bool openFile(const QString& path, int cell = -1);
    // Opens each file in turn; returns how many loaded. `distribute`: the n-th file goes to viewport
    // n (mod the grid size) instead of the active one.
    int openFiles(const QStringList& paths, bool distribute = false, int cell = -1);
    // Shows library clip `row` in viewport `cell` too (what dragging it from the library does).
    bool showClipInCell(int row, int cell);

    render::SceneView* sceneView() const { return m_view; }
    Timeline* timeline() const { return m_timeline; }
    // Clips in the library (each loaded file once).
    int clipCount() const { return int(m_clips.size()); }
    QStringList clipPaths() const;
    // The last load error as shown to the user; empty after a successful load.
    QString lastError() const { return m_lastError; }

    void setFrame(int frame);
    int frame() const;
    void setGridSize(int cells);

    static constexpr int kMaxRecentFiles = 10;
    QStringList recentFiles() const;

signals:
    void clipLoaded(const QString& path);
    void loadFailed(const QString& message);

protected:
    void dragEnterEvent(QDragEnterEvent* event) override;
    void dragMoveEvent(QDragMoveEvent* event) override;
    void dropEvent(QDropEvent* event) override;
    void keyPressEvent(QKeyEvent* event) override;
    void closeEvent(QCloseEvent* event) override;
    bool eventFilter(QObject* watched, QEvent* event) override;

private:
    void onOpenTriggered();
    void onClipsChanged();
    void onLibrarySelectionChanged();
    void onActiveCellChanged(int cell);
    void addRecentFile(const QString& path);
    void rebuildRecentMenu();
    void restoreSettings();
    void saveSettings() const;
    bool acceptsDrop(const QMimeData* mime) const;
    // Handles a drop of files or library clips onto viewport `cell`.
    void dropOnCell(const QMimeData* mime, int cell);
    static QStringList localFiles(const QMimeData* mime);

    struct LoadedClip {
        QString path;
        std::shared_ptr<const io::Clip> clip;
        QColor colour;
        QString unitName;
    };

    render::SceneView* m_view = nullptr;
    Timeline* m_timeline = nullptr;
    MessageBar* m_messageBar = nullptr;
    ClipLibrary* m_clipList = nullptr;
    QWidget* m_properties = nullptr;
    std::vector<QLabel*> m_propertyValues;
    QLabel* m_cellLabel = nullptr;
    QMenu* m_recentMenu = nullptr;
    std::vector<QAction*> m_gridActions;
    std::vector<LoadedClip> m_clips;
    QString m_lastError;
};

} // namespace ms::widgets
