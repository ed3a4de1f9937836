#pragma once
// The studio's main window, a view of the document (widgets/document): a grid of 1 to 12 viewports
// (one SceneView) over a timeline, a clip library dock (drag a clip onto a viewport) and a clip
// properties dock, menus with recent files, settings kept between runs (QSettings), drag and drop of
// clip files from a file manager, errors in a non-modal bar and the status bar. Files load off the
// GUI thread, with a busy bar for big ones.

#include "widgets/document/document.h"
#include "widgets/document/result_mix.h"
#include "widgets/document/stylize_job.h"
#include "widgets/document/workspace_state.h"

#include <QElapsedTimer>
#include <QMainWindow>
#include <QStringList>

#include <memory>
#include <optional>
#include <vector>

class QAction;
class QLabel;
class QMenu;
class QMimeData;
class QProgressBar;

namespace ms::render {
class SceneView;
}

namespace ms::document {
class ClipLoader;
struct LibraryClip;
class Workspace;
class WorkspaceStylizer;
struct WorkspaceResults;
} // namespace ms::document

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
    static constexpr const char* kClipMimeType = document::ClipLibrary::kMimeType;

    // What the command line asks for at start-up; it wins over what the last session saved.
    struct StartOptions {
        QStringList clips;
        int grid = 0; // viewports; 0: as saved
        int frame = 0; // timeline frame once the clips are in
    };
    // The style panel's start from the command line: the content clip restyles right away.
    struct StyleStart {
        QString content;
        QStringList references;
        QString label;
        bool prior = false;
        int samples = 0; // 0: as the panel has it
        int seed = -1;
        double strength = -1;
        bool cleanup = true;
        document::BodyMix mix; // the body mix dock's start
    };

    explicit MainWindow(QWidget* parent = nullptr);
    ~MainWindow() override;

    // Applies the command line: the grid first, then the clips (spread over the viewports when there
    // are several), then the frame once they are loaded.
    void start(const StartOptions& options);
    void startStyling(const StyleStart& options);

    document::Document& document() { return m_doc; }
    render::SceneView* sceneView() const { return m_view; }
    Timeline* timeline() const { return m_timeline; }

    // Queues files for loading (off the GUI thread, in order); each loaded clip joins the library and
    // is shown in viewport `cell` (-1: the active one), or, with `distribute`, the n-th file in
    // viewport n (mod the grid size). On failure the reader's message (file:line:col: ...) goes to
    // the status bar and the message bar, and everything already open stays.
    void openFiles(const QStringList& paths, bool distribute = false, int cell = -1);
    void openFile(const QString& path, int cell = -1) { openFiles({ path }, false, cell); }
    // Files queued or being read.
    int pendingLoads() const;
    // Shows library clip `row` in viewport `cell` too (what dragging it from the library does).
    bool showClipInCell(int row, int cell);
    // Removes library row `row`, asking first when a viewport shows it.
    bool removeClip(int row);

    int clipCount() const { return m_doc.library().count(); }
    // The last load error as shown to the user; empty after a successful load.
    QString lastError() const { return m_lastError; }

    void setGridSize(int cells) { m_doc.options().setGridSize(cells); }

    // --- Stylizing (the style dock) -------------------------------------------------------------
    StylePanel* stylePanel() const { return m_stylePanel; }
    document::StylizeRunner* stylizeRunner() const { return m_runner; }
    // The Style Map dock.
    StyleMapPanel* styleMapPanel() const { return m_styleMap; }
    // Makes library row `row` the content: shown in viewport 1, restyled with the panel's settings.
    bool setContentRow(int row);
    // The content's file ("" without content) and the results shown beside it.
    QString contentPath() const { return m_contentPath; }
    const std::vector<document::StylizeResult>& results() const { return m_results; }
    // Seconds from the last change to its results shown (the grid laid out); 0 before any.
    double lastRestyleSeconds() const { return m_lastRestyleSeconds; }
    // Live updates shown so far (a dragged strength or towards slider).
    int liveUpdatesShown() const { return m_liveUpdatesShown; }
    // Writes the results (favourites and mix too) into `dir` as CONTENT_STYLE_sSEED in the content's format
    // (else BVH) on the content's skeleton, asking before overwriting; false when cancelled or a
    // write failed.
    bool exportResults(const QString& dir) { return exportResults(dir, QString()); }

    // --- Body mix and export ----------------------------------------------------------------------
    MixPanel* mixPanel() const { return m_mixPanel; }
    // The mixed result, shown after the samples, while the body mix is on and can be made.
    const std::optional<document::StylizeResult>& mixResult() const { return m_mix; }
    // What Export lists, in order: the samples, the favourites, then the mix.
    std::vector<const document::StylizeResult*> exportableResults() const;
    // Writes exportableResults()[i] for each i of `which` (empty: all) into `dir` as STEM +
    // `extension` (".bvh", ".fbx", ".gltf", ".glb"; empty: the content's format, else BVH), each
    // file through a temporary (atomic), after one question listing the files that exist; the
    // status bar sums up. False when nothing was chosen, the question was cancelled or a write failed.
    bool exportResults(const QString& dir, const QString& extension, const std::vector<int>& which = {});

    // --- The workspace: undo, project files, autosave, the results' actions ---------------------
    // Every style dock edit goes through it (an undo step); the dock and the grid show its state.
    document::Workspace* workspace() const { return m_workspace; }
    ResultsPanel* resultsPanel() const { return m_resultsPanel; }
    // The favourites' results, shown after the samples in the grid (named "★ ...").
    const std::vector<document::StylizeResult>& favouriteResults() const { return m_favouriteResults; }
    // Results being computed (possibly several requests one after another).
    bool restyling() const;
    void undo();
    void redo();
    // Keeps a sample as a favourite or drops a favourite (a sample that is one drops it too).
    void toggleFavourite(document::ResultRef result);
    // Sample `sample` again with a fresh seed; the other samples stay.
    void rerollSample(int sample);
    // The result becomes the content clip: written beside the project (or into the autosave's
    // scratch folder without one), so that the project reopens it.
    bool useAsContent(document::ResultRef result);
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
    void buildMenus(QDockWidget* library, QDockWidget* properties, QDockWidget* style);
    void buildWorkspaceMenus(QDockWidget* results);
    void restyle();
    void onStylized(const document::WorkspaceResults& results, double seconds);
    // Style dock -> workspace (one undo step), workspace -> style dock, content and results.
    void onPanelEdited();
    void applyWorkspace();
    void ensureContent();
    void attachContent(int row);
    void updateTitle();
    void showResultsList();
    void onSaveProjectTriggered(bool saveAs);
    void onOpenProjectTriggered();
    // Asks before unsaved changes go; false: cancelled.
    bool maybeKeepChanges();
    void showResultMenu(int cell, const QPoint& globalPos);
    // While a slider is dragged: the shown samples with the dock's weights, on the live path.
    void restyleLive();
    bool readyToStyle(const document::StyleSettings& style, bool full);
    void onLiveUpdated(int generation, const std::vector<document::StylizeResult>& results, double seconds);
    // New samples of the same request in the viewports of the shown ones (no new layout, same clock).
    bool replaceResults(const std::vector<document::StylizeResult>& samples);
    bool sameFavourites(const std::vector<document::StylizeResult>& favourites) const;
    void showStyleLayout();
    void removeResults();
    void onExportTriggered();
    // The export dialog with every result checked, or only the active viewport's.
    void openExportDialog(bool activeOnly);
    // Remakes the mixed result from the mix dock's choice; `relayout` shows it in the grid.
    void updateMix(bool relayout = true);
    void replaceMix();
    void onMixEdited();
    void removeMix();
    void onLoaded(const document::LibraryClip& clip, int cell, int batch);
    void onLoadFailed(const QString& path, const QString& message, int batch);
    void onOpenTriggered();
    // Whether viewport `cell` shows the content or one of its results.
    bool showsStyling(int cell) const;
    int cellForOpenedClip();
    // Document -> view (through m_sync), and the panels that follow the view.
    void onViewSynced();
    void applyOptions();
    void showProperties();
    void showActiveCell();
    void addRecentFile(const QString& path);
    void rebuildRecentMenu();
    void restoreSettings();
    void saveSettings() const;
    bool acceptsDrop(const QMimeData* mime) const;
    // Handles a drop of files or library clips onto viewport `cell`.
    void dropOnCell(const QMimeData* mime, int cell);
    static QStringList localFiles(const QMimeData* mime);

    document::Document m_doc;
    document::ClipLoader* m_loader = nullptr;
    render::SceneView* m_view = nullptr;
    Timeline* m_timeline = nullptr;
    MessageBar* m_messageBar = nullptr;
    LibraryPanel* m_clipList = nullptr;
    std::vector<QLabel*> m_propertyValues;
    QLabel* m_cellLabel = nullptr;
    QProgressBar* m_progress = nullptr;
    QMenu* m_recentMenu = nullptr;
    std::vector<QAction*> m_gridActions;
    std::vector<QAction*> m_speedActions;
    QAction* m_linkAction = nullptr;
    QAction* m_followAction = nullptr;
    QAction* m_inPlaceAction = nullptr;
    QAction* m_trajectoryAction = nullptr;
    QAction* m_contactsAction = nullptr;
    QAction* m_halfResAction = nullptr;
    QAction* m_loopAction = nullptr;
    ViewSync* m_sync = nullptr;
    int m_shownGrid = 1; // the grid size the menus show
    bool m_frameWhenSynced = false; // the cameras start following: frame the figures once shown
    int m_nextBatch = 0;
    int m_errorBatch = -1; // batch whose error the message bar shows
    QString m_lastError;
    // Stylizing.
    StylePanel* m_stylePanel = nullptr;
    StyleMapPanel* m_styleMap = nullptr;
    document::StylizeRunner* m_runner = nullptr;
    std::shared_ptr<const io::Clip> m_contentClip;
    QString m_contentPath;
    std::vector<document::StylizeResult> m_results;
    std::vector<const io::Clip*> m_resultClips; // the results' clips in the library
    int m_contentBatch = -1; // the load batch of a file dropped on the content slot
    QString m_loadingContent; // the workspace's content file while it loads
    document::Workspace* m_workspace = nullptr;
    document::WorkspaceStylizer* m_stylizer = nullptr;
    ResultsPanel* m_resultsPanel = nullptr;
    std::vector<document::StylizeResult> m_favouriteResults;
    QAction* m_undoAction = nullptr;
    QAction* m_redoAction = nullptr;
    bool m_applying = false; // the style dock is being set from the workspace
    QPoint m_rightPress; // where the right button went down in the view
    bool m_offerRestore = true;
    QElapsedTimer m_restyleTimer;
    double m_lastRestyleSeconds = 0;
    bool m_preloaded = false;
    bool m_liveShown = false; // live results are shown: the next full ones replace them in place
    int m_liveUpdatesShown = 0;
    // Body mix.
    QDockWidget* m_mixDock = nullptr;
    MixPanel* m_mixPanel = nullptr;
    document::ResultMixer m_mixer;
    std::optional<document::StylizeResult> m_mix;
    const io::Clip* m_mixClip = nullptr; // the mix's clip in the library
};

} // namespace ms::widgets
