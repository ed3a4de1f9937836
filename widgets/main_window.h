#pragma once
// The studio's main window: it lays out the docks and menus around a grid of 1 to 12 viewports (one
// SceneView, a view of the document in widgets/session) over a timeline, and wires them. What it
// does itself: opening clips (the File menu, the command line, drops from a file manager or the
// clip library onto a viewport; read off the GUI thread, with a busy bar for big files), the clip
// properties, the project files and the autosave offer (main_window_project.cpp), and the settings
// kept between runs (QSettings). Errors go to a non-modal message bar and the status bar.
//
// The styling (the workspace, the restyle routes, the results, favourites, mix and export) is the
// StyleController's (widgets/style_controller.h); the window gives it the panels it drives.

#include "widgets/session/document.h"
#include "widgets/style_controller.h"

#include <QMainWindow>
#include <QStringList>

#include <utility>
#include <vector>

class QAction;
class QDockWidget;
class QLabel;
class QMenu;
class QMimeData;
class QProgressBar;

namespace ms::render {
class SceneView;
}

namespace ms::session {
class ClipLoader;
struct LibraryClip;
} // namespace ms::session

namespace ms::widgets {

class LibraryPanel;
class MessageBar;
class MixPanel;
class ResultsPanel;
class StyleMapPanel;
class StylePanel;
class Timeline;
class ViewSync;

class MainWindow : public QMainWindow
{
    Q_OBJECT

public:
    static constexpr const char* kClipMimeType = session::ClipLibrary::kMimeType;

    // What the command line asks for at start-up; it wins over what the last session saved.
    struct StartOptions {
        QStringList clips;
        int grid = 0; // viewports; 0: as saved
        int frame = 0; // timeline frame once the clips are in
    };

    explicit MainWindow(QWidget* parent = nullptr);
    ~MainWindow() override;

    // Applies the command line: the grid first, then the clips (spread over the viewports when there
    // are several), then the frame once they are loaded.
    void start(const StartOptions& options);
    // The style dock's start from the command line (no autosave is offered then).
    void startStyling(const StyleController::Start& options);

    session::Document& document() { return m_doc; }
    render::SceneView* sceneView() const { return m_view; }
    Timeline* timeline() const { return m_timeline; }
    StyleController& styling() const { return *m_styling; }
    StylePanel* stylePanel() const { return m_stylePanel; }
    ResultsPanel* resultsPanel() const { return m_resultsPanel; }
    MixPanel* mixPanel() const { return m_mixPanel; }
    StyleMapPanel* styleMapPanel() const { return m_styleMap; }

    // Queues files for loading (off the GUI thread, in order) and returns their load batch; each
    // loaded clip joins the library and is shown in viewport `cell` (-1: where File > Open puts it),
    // or, with `distribute`, the n-th file in viewport n (mod the grid size). On failure the
    // reader's message (file:line:col: ...) goes to the status bar and the message bar, and
    // everything already open stays.
    int openFiles(const QStringList& paths, bool distribute = false, int cell = -1);
    void openFile(const QString& path, int cell = -1) { openFiles({ path }, false, cell); }
    // Files queued or being read.
    int pendingLoads() const;
    // Shows library clip `row` in viewport `cell` too (what dragging it from the library does).
    bool showClipInCell(int row, int cell);
    // Removes library row `row`, asking first when a viewport shows it.
    bool removeClip(int row);
    int clipCount() const { return m_doc.library().count(); }
    void setGridSize(int cells);
    // The last load or project error as shown to the user; empty after a success.
    QString lastError() const { return m_lastError; }

    // Project files; errors go to the message bar (file:line: what was expected) and return false.
    bool saveProject(const QString& path);
    bool openProject(const QString& path);
    // A leftover autosave (the studio crashed) is offered for restore once the window shows; off
    // for a window started with a content clip from the command line.
    void offerAutosaveRestore();
    void setOfferAutosaveRestore(bool on) { m_offerRestore = on; }

    static constexpr int kMaxRecentFiles = 10;
    QStringList recentFiles() const;

protected:
    void dragEnterEvent(QDragEnterEvent* event) override;
    void dragMoveEvent(QDragMoveEvent* event) override;
    void dropEvent(QDropEvent* event) override;
    void keyPressEvent(QKeyEvent* event) override;
    void closeEvent(QCloseEvent* event) override;
    // The first show starts loading the supervised stylizer (its labels fill the style dock).
    void showEvent(QShowEvent* event) override;
    bool eventFilter(QObject* watched, QEvent* event) override;

private:
    // Layout: the centre and the status bar, the docks (returned in the View menu's order), the
    // menus; the project actions and Edit (main_window_project.cpp).
    void buildCentre();
    std::vector<QDockWidget*> buildDocks();
    void buildMenus(const std::vector<QDockWidget*>& docks);
    void buildProjectMenus();
    void onLoaded(const session::LibraryClip& clip, int cell, int batch);
    void onLoadFailed(const QString& path, const QString& message, int batch);
    void onOpenTriggered();
    int cellForOpenedClip();
    // The panels that follow the view and the options: the timeline's contacts, the menus, the status.
    void onViewSynced();
    void applyOptions();
    void showProperties();
    void showActiveCell();
    void addRecentFile(const QString& path);
    void rebuildRecentMenu();
    void restoreSettings();
    void saveSettings() const;
    // Projects (main_window_project.cpp).
    void updateTitle();
    void onSaveProjectTriggered(bool saveAs);
    void onOpenProjectTriggered();
    bool maybeKeepChanges(); // asks before unsaved changes go; false: cancelled
    // Drops of files or library clips onto the window or viewport `cell`.
    bool acceptsDrop(const QMimeData* mime) const;
    void dropOnCell(const QMimeData* mime, int cell);

    session::Document m_doc;
    session::ClipLoader* m_loader = nullptr;
    render::SceneView* m_view = nullptr;
    ViewSync* m_sync = nullptr;
    StyleController* m_styling = nullptr;
    // Widgets.
    Timeline* m_timeline = nullptr;
    MessageBar* m_messageBar = nullptr;
    LibraryPanel* m_clipList = nullptr;
    StylePanel* m_stylePanel = nullptr;
    ResultsPanel* m_resultsPanel = nullptr;
    MixPanel* m_mixPanel = nullptr;
    StyleMapPanel* m_styleMap = nullptr;
    std::vector<QLabel*> m_propertyValues;
    QLabel* m_cellLabel = nullptr;
    QProgressBar* m_progress = nullptr;
    // Menus: the actions that show a state (checked from the options and the clock).
    QMenu* m_recentMenu = nullptr;
    std::vector<QAction*> m_gridActions;
    std::vector<std::pair<QAction*, bool (session::ViewOptions::*)() const>> m_optionActions;
    QAction* m_undoAction = nullptr;
    QAction* m_redoAction = nullptr;
    // State.
    int m_shownGrid = 1; // the grid size the status bar last spoke of
    int m_nextBatch = 0;
    int m_errorBatch = -1; // batch whose error the message bar shows
    QString m_lastError;
    QPoint m_rightPress; // where the right button went down in the view
    bool m_offerRestore = true;
};

} // namespace ms::widgets
