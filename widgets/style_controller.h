#pragma once
// The studio's styling, apart from the window that shows it: the workspace (what the Style and Body
// Mix docks set, one undo step an edit), the content clip, the two restyle routes (the full one
// through the workspace stylizer, which keeps results by what made them, and the live one while the
// strength or mix slider is dragged), the results (samples, favourites, the body mix) in the
// document's library and the grid, the results' actions and their export.
//
// It owns no widget: it drives the panels the main window lays out and gives it, and says what
// happened in the window's message bar and status bar. Files are read by the window's loader: the
// controller asks for the content through ContentOpener and is handed the loaded clip back.

#include "widgets/session/document.h"
#include "widgets/session/result_mix.h"
#include "widgets/session/stylize_job.h"
#include "widgets/session/workspace_state.h"

#include <QElapsedTimer>
#include <QObject>
#include <QStringList>

#include <functional>
#include <memory>
#include <optional>
#include <vector>

class QPoint;
class QStatusBar;
class QWidget;

namespace ms::render {
class SceneView;
}

namespace ms::session {
class Workspace;
class WorkspaceStylizer;
struct WorkspaceResults;
} // namespace ms::session

namespace ms::widgets {

class MessageBar;
class MixPanel;
class ResultsPanel;
class StyleMapPanel;
class StylePanel;
class ViewSync;

class StyleController : public QObject
{
    Q_OBJECT

public:
    // The widgets it drives, all of them the window's.
    struct Panels {
        StylePanel* style = nullptr;
        ResultsPanel* results = nullptr;
        MixPanel* mix = nullptr;
        StyleMapPanel* map = nullptr;
        MessageBar* messages = nullptr;
        QStatusBar* status = nullptr;
        QWidget* window = nullptr; // the parent of its questions, dialogs and menus
    };
    // Queues a file for reading into viewport 1 and returns its load batch (the window's loader).
    using ContentOpener = std::function<int(const QString& path)>;

    // What the command line asks for: the content clip restyles right away.
    struct Start {
        QString content;
        QStringList references;
        QString label;
        bool prior = false;
        int samples = 0; // 0: as the panel has it
        int seed = -1;
        double strength = -1;
        bool cleanup = true;
        session::BodyMix mix; // the body mix dock's start
    };

    StyleController(session::Document& doc, render::SceneView& view, ViewSync& sync, const Panels& panels,
        ContentOpener openContent, QObject* parent = nullptr);
    ~StyleController() override;

    // A new workspace from `start` (nothing to undo before it); nothing without a content.
    void start(const Start& start);
    // Starts loading the supervised stylizer once (its labels fill the style dock), off the GUI thread.
    void preloadLabels();

    // The loads the controller asked for: the window hands the clip back (it is in the library at
    // `row`) or says the file failed.
    bool isContentLoad(int batch) const { return batch >= 0 && batch == m_contentBatch; }
    void contentLoaded(int row);
    void contentFailed();

    // --- Content and results ----------------------------------------------------------------------
    // Makes library row `row` the content: shown in viewport 1, restyled with the dock's settings.
    bool setContentRow(int row);
    // The content's file ("" without content) and the results shown beside it.
    QString contentPath() const { return m_contentPath; }
    const std::vector<session::StylizeResult>& results() const { return m_results; }
    // The favourites' results, shown after the samples in the grid (named "★ ...").
    const std::vector<session::StylizeResult>& favouriteResults() const { return m_favouriteResults; }
    // The mixed result, shown after the samples, while the body mix is on and can be made.
    const std::optional<session::StylizeResult>& mixResult() const { return m_mix; }
    // Whether viewport `cell` shows the content or one of its results.
    bool showsStyling(int cell) const;
    // Results being computed (possibly several requests one after another), or the content read.
    bool restyling() const;
    // Seconds from the last change to its results shown (the grid laid out); 0 before any.
    double lastRestyleSeconds() const { return m_lastRestyleSeconds; }
    // Live updates shown so far (a dragged strength or towards slider).
    int liveUpdatesShown() const { return m_liveUpdatesShown; }

    session::Workspace* workspace() const { return m_workspace; }
    session::StylizeRunner* runner() const { return m_runner; }

    // --- The results' actions (each an undo step) -------------------------------------------------
    void undo();
    void redo();
    // Keeps a sample as a favourite or drops a favourite (a sample that is one drops it too).
    void toggleFavourite(session::ResultRef result);
    // Sample `sample` again with a fresh seed; the other samples stay.
    void rerollSample(int sample);
    // The result becomes the content clip: written beside the project (or into the autosave's
    // scratch folder without one), so that the project reopens it.
    bool useAsContent(session::ResultRef result);
    // The result's actions for viewport `cell` (viewport 1 holds the content, which has none).
    void showResultMenu(int cell, const QPoint& globalPos);

    // --- Export -----------------------------------------------------------------------------------
    // What Export lists, in order: the samples, the favourites, then the mix.
    std::vector<const session::StylizeResult*> exportableResults() const;
    // Writes exportableResults()[i] for each i of `which` (empty: all) into `dir` as STEM +
    // `extension` (".bvh", ".fbx", ".gltf", ".glb"; empty: the content's format, else BVH) on the
    // content's skeleton, each file through a temporary (atomic), after one question listing the
    // files that exist; the status bar sums up. False when nothing was chosen, the question was
    // cancelled or a write failed.
    bool exportResults(const QString& dir, const QString& extension = QString(), const std::vector<int>& which = {});
    // The export dialog with every result checked, or only the active viewport's.
    void openExportDialog(bool activeOnly);

private:
    // Style dock -> workspace (one undo step); workspace -> docks, content and results.
    void onPanelEdited();
    void applyWorkspace();
    void onLabelsReady(const QStringList& labels);
    void ensureContent();
    void attachContent(int row);
    void showResultsList();
    // The full route: the workspace's state through the workspace stylizer.
    void restyle();
    bool readyToStyle(const session::StyleSettings& style, bool full);
    void onStylized(const session::WorkspaceResults& results, double seconds);
    // The live route, while a slider is dragged: the shown samples with the dock's weights.
    void restyleLive();
    void onLiveUpdated(const std::vector<session::StylizeResult>& results, double seconds);
    // New samples of the same request in the viewports of the shown ones (no new layout, same clock).
    bool replaceResults(const std::vector<session::StylizeResult>& samples);
    bool sameFavourites(const std::vector<session::StylizeResult>& favourites) const;
    void showStyleLayout();
    void removeResults();
    // The body mix: remade from the dock's choice (`relayout` shows it in the grid), or in place.
    void onMixEdited();
    void updateMix(bool relayout = true);
    void replaceMix();
    void removeMix();
    void showStatus(const QString& text);
    void showError(const QString& text);

    session::Document& m_doc;
    render::SceneView& m_view;
    ViewSync& m_sync;
    Panels m_panels;
    ContentOpener m_openContent;
    session::Workspace* m_workspace = nullptr;
    session::StylizeRunner* m_runner = nullptr;
    session::WorkspaceStylizer* m_stylizer = nullptr;
    session::ResultMixer m_mixer;

    std::shared_ptr<const io::Clip> m_contentClip;
    QString m_contentPath;
    int m_contentBatch = -1; // the load batch of the content's file
    QString m_loadingContent; // the workspace's content file while it loads
    std::vector<session::StylizeResult> m_results;
    std::vector<session::StylizeResult> m_favouriteResults;
    std::vector<const io::Clip*> m_resultClips; // the samples' then the favourites' clips in the library
    std::optional<session::StylizeResult> m_mix;
    const io::Clip* m_mixClip = nullptr; // the mix's clip in the library

    bool m_applying = false; // the docks are being set from the workspace
    bool m_preloaded = false;
    bool m_liveShown = false; // live results are shown: the next full ones replace them in place
    int m_liveUpdatesShown = 0;
    bool m_frameWhenSynced = false; // the cameras start following: frame the figures once shown
    QElapsedTimer m_restyleTimer;
    double m_lastRestyleSeconds = 0;
};

} // namespace ms::widgets
