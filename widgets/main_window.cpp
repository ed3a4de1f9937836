#include "widgets/main_window.h"

#include "render/palette.h"
#include "render/scene_view.h"
#include "widgets/about_dialog.h"
#include "widgets/document/clip_loader.h"
#include "widgets/document/workspace.h"
#include "widgets/document/workspace_stylizer.h"
#include "widgets/export_dialog.h"
#include "widgets/library_panel.h"
#include "widgets/message_bar.h"
#include "widgets/mix_panel.h"
#include "widgets/results_panel.h"
#include "widgets/shortcuts_dialog.h"
#include "widgets/style_map_view.h"
#include "widgets/style_panel.h"
#include "widgets/timeline.h"
#include "widgets/view_sync.h"

#include <QAction>
#include <QActionGroup>
#include <QApplication>
#include <QCloseEvent>
#include <QContextMenuEvent>
#include <QDockWidget>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QKeyEvent>
#include <QKeySequence>
#include <QLabel>
#include <QMenu>
#include <QMenuBar>
#include <QMessageBox>
#include <QMimeData>
#include <QMouseEvent>
#include <QProgressBar>
#include <QScreen>
#include <QSettings>
#include <QStatusBar>
#include <QTimer>
#include <QUrl>
#include <QVBoxLayout>

#include "io/clip_file.h"

#include <algorithm>
#include <filesystem>

namespace ms::widgets {

namespace {

const QString kRecentFilesKey = QStringLiteral("recentFiles");
const QString kLastDirKey = QStringLiteral("lastOpenDir");
const QString kGeometryKey = QStringLiteral("window/geometry");
const QString kStateKey = QStringLiteral("window/state");
const QString kGridKey = QStringLiteral("view/grid");
const QString kTrajectoryKey = QStringLiteral("view/trajectory");
const QString kContactsKey = QStringLiteral("view/contacts");
const QString kLoopKey = QStringLiteral("playback/loop");
const QString kFastKey = QStringLiteral("playback/halfResolution");

// Files at least this big show a busy bar while they load.
constexpr qint64 kBigFile = 4 << 20;

const char* const kPropertyNames[]
    = { "Name", "Format", "Joints", "Frames", "Frame rate", "Duration", "Unit", "Viewports", "Path" };

} // namespace

MainWindow::MainWindow(QWidget* parent)
    : QMainWindow(parent)
{
    setWindowTitle(tr("MotionStyle Studio"));
    setAcceptDrops(true);
    // A first start fills most of the screen, and the docks are sized below against that width (a
    // 1366x768 laptop gets the whole screen, the viewports what the docks leave).
    const QSize screenSize = screen()->availableGeometry().size();
    resize(std::min(1600, screenSize.width()), std::min(1000, screenSize.height()));
    m_loader = new document::ClipLoader(this);

    // Centre: message bar, viewports, timeline.
    auto* centre = new QWidget(this);
    auto* layout = new QVBoxLayout(centre);
    layout->setContentsMargins(0, 0, 0, 0);
    layout->setSpacing(0);
    m_messageBar = new MessageBar(centre);
    m_view = new render::SceneView(centre);
    m_view->setObjectName(QStringLiteral("sceneView"));
    m_view->setAcceptDrops(true);
    m_view->installEventFilter(this);
    m_timeline = new Timeline(m_doc, centre);
    layout->addWidget(m_messageBar);
    layout->addWidget(m_view, 1);
    layout->addWidget(m_timeline);
    setCentralWidget(centre);

    // Clip library.
    auto* dock = new QDockWidget(tr("Clip Library"), this);
    dock->setObjectName(QStringLiteral("clipDock"));
    m_clipList = new LibraryPanel(m_doc.library(), dock);
    dock->setWidget(m_clipList);
    addDockWidget(Qt::LeftDockWidgetArea, dock);
    connect(m_clipList->selectionModel(), &QItemSelectionModel::currentRowChanged, this, &MainWindow::showProperties);
    connect(
        m_clipList, &LibraryPanel::showRequested, this, [this](int row) { showClipInCell(row, m_view->activeCell()); });
    connect(m_clipList, &LibraryPanel::removeRequested, this, &MainWindow::removeClip);

    // Clip properties.
    auto* propertiesDock = new QDockWidget(tr("Clip Properties"), this);
    propertiesDock->setObjectName(QStringLiteral("propertiesDock"));
    auto* properties = new QWidget(propertiesDock);
    properties->setObjectName(QStringLiteral("clipProperties"));
    auto* form = new QFormLayout(properties);
    for (const char* name : kPropertyNames) {
        auto* value = new QLabel(QStringLiteral("-"), properties);
        value->setObjectName(QStringLiteral("property_")
            + QString::fromLatin1(name).toLower().replace(QLatin1Char(' '), QLatin1Char('_')));
        value->setTextInteractionFlags(Qt::TextSelectableByMouse);
        value->setWordWrap(true);
        form->addRow(tr(name) + QLatin1Char(':'), value);
        m_propertyValues.push_back(value);
    }
    propertiesDock->setWidget(properties);
    addDockWidget(Qt::LeftDockWidgetArea, propertiesDock);

    // Style: content and reference slots, source, samples, seed, strength, clean-up.
    auto* styleDock = new QDockWidget(tr("Style"), this);
    styleDock->setObjectName(QStringLiteral("styleDock"));
    m_stylePanel = new StylePanel(styleDock);
    styleDock->setWidget(m_stylePanel);
    addDockWidget(Qt::RightDockWidgetArea, styleDock);
    m_runner = new document::StylizeRunner(this);
    m_workspace = new document::Workspace(this);
    m_workspace->setAutosaveEnabled(true);
    m_stylizer = new document::WorkspaceStylizer(m_runner, this);
    connect(m_stylePanel, &StylePanel::changed, this, &MainWindow::onPanelEdited);
    connect(m_workspace, &document::Workspace::changed, this, &MainWindow::applyWorkspace);
    connect(m_workspace, &document::Workspace::historyChanged, this, &MainWindow::updateTitle);
    connect(m_stylePanel, &StylePanel::liveChanged, this, &MainWindow::restyleLive);
    connect(m_stylePanel->towardsReferenceSlot(), &ClipSlot::dropped, this, [this](const QStringList&, int row) {
        if (row >= 0 && row < m_doc.library().count()) // dropped files the panel takes itself
            m_stylePanel->setTowardsReferences({ m_doc.library().at(row).path });
    });
    connect(m_stylePanel, &StylePanel::contentDropped, this, [this](const QStringList& files, int row) {
        if (row >= 0) {
            setContentRow(row);
        } else if (!files.isEmpty()) {
            m_contentBatch = m_nextBatch;
            openFiles(files.mid(0, 1), false, 0);
        }
    });
    connect(m_stylePanel->referenceSlot(), &ClipSlot::dropped, this, [this](const QStringList& files, int row) {
        if (row >= 0 && row < m_doc.library().count())
            m_stylePanel->setReferences({ m_doc.library().at(row).path });
        else if (!files.isEmpty())
            m_stylePanel->setReferences(files);
    });
    for (ClipSlot* slot :
        { m_stylePanel->contentSlot(), m_stylePanel->referenceSlot(), m_stylePanel->towardsReferenceSlot() })
        connect(slot, &ClipSlot::refused, this, [this](const QString& message) {
            m_messageBar->showMessage(message, MessageBar::Kind::Error);
            statusBar()->showMessage(message);
        });
    connect(m_stylizer, &document::WorkspaceStylizer::busyChanged, m_stylePanel, &StylePanel::setBusy);
    connect(m_runner, &document::StylizeRunner::labelsReady, this, [this](const QStringList& labels) {
        {
            const QSignalBlocker block(m_stylePanel);
            m_stylePanel->setLabels(labels);
        }
        document::WorkspaceState s = m_workspace->state();
        if (s.style.label.isEmpty() && !labels.isEmpty()) {
            s.style.label = labels.front(); // what the dock shows first: not a user's change
            m_workspace->amend(s); // applies and restyles
            return;
        }
        // A known label restyled already (the job loads the model itself): only the dock follows.
        if (!s.style.label.isEmpty()) {
            const QSignalBlocker block(m_stylePanel);
            if (!m_stylePanel->setLabel(s.style.label))
                m_messageBar->showMessage(
                    tr("The model has no style label '%1'").arg(s.style.label), MessageBar::Kind::Error);
        }
    });
    connect(m_stylizer, &document::WorkspaceStylizer::finished, this, &MainWindow::onStylized);
    connect(m_runner, &document::StylizeRunner::updated, this, &MainWindow::onLiveUpdated);
    connect(m_runner, &document::StylizeRunner::failed, this, [this](int, const QString& message) {
        m_stylePanel->setStatus(tr("Stylizing failed: %1").arg(message));
        m_messageBar->showMessage(tr("Stylizing failed: %1").arg(message), MessageBar::Kind::Error);
    });

    // Results: the samples and favourites, each with its actions.
    auto* resultsDock = new QDockWidget(tr("Results"), this);
    resultsDock->setObjectName(QStringLiteral("resultsDock"));
    m_resultsPanel = new ResultsPanel(resultsDock);
    resultsDock->setWidget(m_resultsPanel);
    addDockWidget(Qt::RightDockWidgetArea, resultsDock);
    connect(m_resultsPanel, &ResultsPanel::favouriteToggled, this, &MainWindow::toggleFavourite);
    connect(m_resultsPanel, &ResultsPanel::rerollRequested, this, &MainWindow::rerollSample);
    connect(m_resultsPanel, &ResultsPanel::useAsContentRequested, this, &MainWindow::useAsContent);

    // Body mix: upper body from one result, lower body from another, one more result in the grid.
    m_mixDock = new QDockWidget(tr("Body Mix"), this);
    m_mixDock->setObjectName(QStringLiteral("mixDock"));
    m_mixPanel = new MixPanel(m_mixDock);
    m_mixDock->setWidget(m_mixPanel);
    addDockWidget(Qt::RightDockWidgetArea, m_mixDock);
    // Stacked in one column the four docks leave the results list two rows; the mix is a tab beside it.
    tabifyDockWidget(resultsDock, m_mixDock);
    resultsDock->raise();
    connect(m_mixPanel, &MixPanel::changed, this, &MainWindow::onMixEdited);

    buildMenus(dock, propertiesDock, styleDock);
    buildWorkspaceMenus(resultsDock);

    // Style map: the t-SNE map of a library folder; clicking a clip makes it the style reference.
    auto* mapDock = new QDockWidget(tr("Style Map"), this);
    mapDock->setObjectName(QStringLiteral("styleMapDock"));
    m_styleMap = new StyleMapPanel(mapDock);
    mapDock->setWidget(m_styleMap);
    // Below the library on the left, as wide as the left column: on a 1366x768 screen the right
    // column holds the style dock and the results, and the map keeps about 340x300 pixels.
    addDockWidget(Qt::LeftDockWidgetArea, mapDock);
    splitDockWidget(dock, mapDock, Qt::Vertical);
    // The properties are a tab beside the library, tabbed only now: a dock split from a tabbed one
    // would become another tab instead of the map below.
    tabifyDockWidget(dock, propertiesDock);
    dock->raise();
    resizeDocks({ dock, mapDock }, { 200, 420 }, Qt::Vertical);
    resizeDocks({ dock, styleDock }, { 340, 330 }, Qt::Horizontal);
    for (QAction* menu : menuBar()->actions()) // beside the other docks in View
        if (menu->menu() && menu->text() == tr("&View"))
            menu->menu()->addAction(mapDock->toggleViewAction());
    connect(m_styleMap, &StyleMapPanel::clipActivated, this, [this](const QString& file) {
        m_stylePanel->setReferences({ file }); // the source becomes Reference; changed() restyles
        statusBar()->showMessage(tr("Style reference: %1").arg(QFileInfo(file).fileName()));
    });

    m_cellLabel = new QLabel(this);
    m_progress = new QProgressBar(this);
    m_progress->setObjectName(QStringLiteral("loadProgress"));
    m_progress->setRange(0, 0); // busy: the readers report no progress of their own
    m_progress->setMaximumWidth(160);
    m_progress->hide();
    statusBar()->addPermanentWidget(m_progress);
    statusBar()->addPermanentWidget(m_cellLabel);
    statusBar()->showMessage(tr("Open or drop a BVH, FBX or glTF clip."));

    // Document -> views.
    m_sync = new ViewSync(m_doc, *m_view, this);
    connect(m_sync, &ViewSync::synced, this, &MainWindow::onViewSynced);
    connect(&m_doc.library(), &document::ClipLibrary::dataChanged, this, &MainWindow::showProperties);
    connect(&m_doc.options(), &document::ViewOptions::changed, this, &MainWindow::applyOptions);
    connect(m_view, &render::SceneView::activeCellChanged, this, &MainWindow::showActiveCell);
    // Loading.
    connect(m_loader, &document::ClipLoader::started, this, [this](const QString& path, qint64 bytes) {
        if (bytes < kBigFile)
            return;
        m_progress->show();
        statusBar()->showMessage(tr("Loading %1 (%2 MB)...").arg(QFileInfo(path).fileName()).arg(bytes >> 20));
    });
    connect(m_loader, &document::ClipLoader::loaded, this, &MainWindow::onLoaded);
    connect(m_loader, &document::ClipLoader::failed, this,
        [this](const QString& path, const QString& message, int, int batch) { onLoadFailed(path, message, batch); });
    connect(m_loader, &document::ClipLoader::idle, m_progress, &QWidget::hide);

    restoreSettings();
    applyOptions();
    showActiveCell();
    updateTitle();
}

MainWindow::~MainWindow() = default;

void MainWindow::buildMenus(QDockWidget* library, QDockWidget* properties, QDockWidget* style)
{
    document::Clock& clock = m_doc.clock();
    document::ViewOptions& options = m_doc.options();
    auto addToggle = [&](QMenu* menu, const QString& text, const char* name, auto slot) {
        QAction* a = menu->addAction(text);
        a->setObjectName(QString::fromLatin1(name));
        a->setCheckable(true);
        connect(a, &QAction::toggled, this, slot);
        return a;
    };

    QMenu* file = menuBar()->addMenu(tr("&File"));
    QAction* open = file->addAction(tr("&Open..."), this, &MainWindow::onOpenTriggered);
    open->setShortcut(QKeySequence::Open);
    m_recentMenu = file->addMenu(tr("Open &Recent"));
    file->addAction(tr("&Clear Viewport"), this, [this] { m_doc.library().clearCell(m_view->activeCell()); });
    QAction* remove = file->addAction(tr("&Remove Clip from Library"), this, [this] {
        if (m_clipList->currentRow() >= 0)
            removeClip(m_clipList->currentRow());
    });
    remove->setObjectName(QStringLiteral("removeClipAction"));
    QAction* exportResults = file->addAction(tr("&Export Results..."), this, &MainWindow::onExportTriggered);
    exportResults->setObjectName(QStringLiteral("exportResultsAction"));
    QAction* exportThis = file->addAction(tr("Export &This Result..."), this, [this] { openExportDialog(true); });
    exportThis->setObjectName(QStringLiteral("exportThisResultAction"));
    file->addSeparator();
    QAction* quit = file->addAction(tr("&Quit"), this, &QWidget::close);
    quit->setShortcut(QKeySequence::Quit);

    QMenu* view = menuBar()->addMenu(tr("&View"));
    QAction* frameAll = view->addAction(tr("&Frame All\tF"), m_view, &render::SceneView::frameAll);
    frameAll->setShortcuts({ QKeySequence(Qt::Key_F), QKeySequence(Qt::Key_Home) });
    QMenu* grid = view->addMenu(tr("&Grid"));
    auto* gridGroup = new QActionGroup(this);
    for (int n = 1; n <= document::ViewOptions::kMaxCells; ++n) {
        QAction* a = grid->addAction(tr("%1 viewport(s)").arg(n), this, [this, n] { setGridSize(n); });
        a->setCheckable(true);
        if (n <= 9)
            a->setShortcut(QKeySequence(Qt::CTRL | Qt::Key(Qt::Key_0 + n)));
        gridGroup->addAction(a);
        m_gridActions.push_back(a);
    }
    m_linkAction
        = addToggle(view, tr("&Link Cameras"), "linkAction", [&options](bool on) { options.setLinkedCameras(on); });
    m_followAction
        = addToggle(view, tr("F&ollow Root"), "followAction", [&options](bool on) { options.setFollowRoot(on); });
    m_inPlaceAction
        = addToggle(view, tr("&In Place"), "inPlaceAction", [&options](bool on) { options.setInPlace(on); });
    m_trajectoryAction = addToggle(
        view, tr("Root &Trajectory"), "trajectoryAction", [&options](bool on) { options.setTrajectoryVisible(on); });
    m_contactsAction = addToggle(
        view, tr("Foot &Contacts"), "contactsAction", [&options](bool on) { options.setContactsVisible(on); });
    view->addSeparator();
    view->addAction(library->toggleViewAction());
    view->addAction(properties->toggleViewAction());
    view->addAction(style->toggleViewAction());
    view->addAction(m_mixDock->toggleViewAction());

    // Playback. Space is a window shortcut, so it works whichever widget has the focus (the library
    // too); the arrows stay with widgets that use them (the library's rows) and reach the timeline
    // through keyPressEvent otherwise.
    QMenu* playback = menuBar()->addMenu(tr("&Playback"));
    QAction* play = playback->addAction(tr("Play / Pause"), &clock, &document::Clock::togglePlay);
    play->setObjectName(QStringLiteral("playAction"));
    play->setShortcut(QKeySequence(Qt::Key_Space));
    play->setShortcutContext(Qt::WindowShortcut);
    playback->addAction(tr("Next Frame\tRight"), &clock, [&clock] { clock.step(1); });
    playback->addAction(tr("Previous Frame\tLeft"), &clock, [&clock] { clock.step(-1); });
    playback->addAction(tr("10 Frames Forward\tUp"), &clock, [&clock] { clock.step(10); });
    playback->addAction(tr("10 Frames Back\tDown"), &clock, [&clock] { clock.step(-10); });
    playback->addAction(tr("First Frame"), &clock, [&clock] { clock.seek(0.0); });
    playback->addAction(tr("Last Frame\tEnd"), &clock, [&clock] { clock.seek(clock.duration()); });
    m_loopAction = addToggle(playback, tr("&Loop"), "loopAction", [&clock](bool on) { clock.setLoop(on); });
    m_halfResAction = addToggle(playback, tr("&Half Resolution While Playing"), "fastPlaybackAction",
        [&options](bool on) { options.setHalfResolutionWhilePlaying(on); });
    m_halfResAction->setToolTip(
        tr("Render a quarter of the pixels during playback (the paused frame is full resolution)"));
    QMenu* speed = playback->addMenu(tr("&Speed"));
    speed->setObjectName(QStringLiteral("speedMenu"));
    auto* speedGroup = new QActionGroup(this);
    for (double s : document::Clock::kSpeeds) {
        QAction* a = speed->addAction(QStringLiteral("%1x").arg(s), &clock, [&clock, s] { clock.setSpeed(s); });
        a->setCheckable(true);
        a->setData(s);
        speedGroup->addAction(a);
        m_speedActions.push_back(a);
    }
    auto showSpeed = [this](double s) {
        for (QAction* a : m_speedActions)
            a->setChecked(a->data().toDouble() == s);
    };
    connect(&clock, &document::Clock::speedChanged, this, showSpeed);
    connect(&clock, &document::Clock::loopChanged, m_loopAction, &QAction::setChecked);
    showSpeed(clock.speed());
    m_loopAction->setChecked(clock.loop());

    QMenu* help = menuBar()->addMenu(tr("&Help"));
    QAction* keys = help->addAction(tr("&Keyboard Shortcuts"), this, [this] { showShortcutsDialog(this); });
    keys->setObjectName(QStringLiteral("shortcutsAction"));
    keys->setShortcut(QKeySequence(Qt::Key_F1));
    help->addAction(tr("&About MotionStyle"), this, [this] { showAboutDialog(this); })
        ->setObjectName(QStringLiteral("aboutAction"));
    rebuildRecentMenu();
}

void MainWindow::startStyling(const StyleStart& options)
{
    if (options.content.isEmpty())
        return;
    // A new workspace from the command line (nothing to undo before it).
    document::WorkspaceState s = m_workspace->state();
    document::StyleSettings& style = s.style;
    if (options.samples > 0)
        style.samples = options.samples;
    if (options.seed >= 0)
        style.seed = static_cast<unsigned long long>(options.seed);
    if (options.strength >= 0)
        style.strength = options.strength;
    style.cleanup = options.cleanup;
    if (!options.references.isEmpty()) {
        style.source = document::StyleSettings::Source::Reference;
        style.references.clear();
        for (const QString& r : options.references)
            style.references << QFileInfo(r).absoluteFilePath();
    } else if (options.prior) {
        style.source = document::StyleSettings::Source::Prior;
    } else if (!options.label.isEmpty()) {
        style.source = document::StyleSettings::Source::Label;
        style.label = options.label;
    }
    s.content = QFileInfo(options.content).absoluteFilePath();
    s.mix = options.mix;
    document::resetSeeds(s);
    m_offerRestore = false;
    m_workspace->reset(s);
}

void MainWindow::start(const StartOptions& options)
{
    if (options.grid > 0)
        setGridSize(options.grid);
    QStringList clips = options.clips;
    for (int i = clips.size() - 1; i >= 0; --i)
        if (QFileInfo(clips[i]).suffix() == QLatin1String(document::kProjectSuffix)) {
            m_offerRestore = false; // the project asked for wins over an autosave
            openProject(clips.takeAt(i));
        }
    openFiles(clips, /*distribute=*/m_doc.options().gridSize() > 1);
    if (options.frame > 0 && !options.clips.isEmpty())
        connect(
            m_loader, &document::ClipLoader::idle, this,
            [this, frame = options.frame] { m_doc.clock().seekFrame(frame); }, Qt::SingleShotConnection);
}

void MainWindow::openFiles(const QStringList& paths, bool distribute, int cell)
{
    const int batch = m_nextBatch++;
    for (int i = 0; i < paths.size(); ++i)
        m_loader->load(paths[i], distribute ? i % m_doc.options().gridSize() : cell, batch);
}

int MainWindow::pendingLoads() const
{
    return m_loader->pending();
}

void MainWindow::onLoaded(const document::LibraryClip& clip, int cell, int batch)
{
    m_lastError.clear();
    const int row = m_doc.library().add(clip);
    if (batch == m_contentBatch) {
        m_contentBatch = -1;
        m_clipList->setCurrentRow(row);
        addRecentFile(clip.path);
        m_messageBar->hide();
        const QString path = QFileInfo(clip.path).absoluteFilePath();
        if (path == m_loadingContent) { // the workspace's content, read
            m_loadingContent.clear();
            ensureContent();
            restyle();
        } else { // a file dropped on the content slot: the user's change
            setContentRow(row);
        }
        return;
    }
    if (cell < 0)
        cell = cellForOpenedClip();
    m_clipList->setCurrentRow(row);
    const QString name = QFileInfo(clip.path).fileName();
    if (cell < 0) {
        statusBar()->showMessage(tr("Loaded %1 into the library: every viewport shows a result (%2)")
                                     .arg(name, document::clipSummary(*clip.clip, clip.unitName)));
    } else {
        m_doc.library().show(row, cell);
        statusBar()->showMessage(tr("Loaded %1 into viewport %2 (%3)")
                                     .arg(name)
                                     .arg(cell + 1)
                                     .arg(document::clipSummary(*clip.clip, clip.unitName)));
    }
    // A success after the batch that failed: the newest action worked, the banner goes. Within the
    // failing batch it stays.
    if (m_messageBar->isVisible() && m_messageBar->kind() == MessageBar::Kind::Error && m_errorBatch != batch)
        m_messageBar->hide();
    if (m_messageBar->isVisible() && m_errorBatch == batch)
        statusBar()->showMessage(m_messageBar->text());
    addRecentFile(clip.path);
}

void MainWindow::onLoadFailed(const QString& path, const QString& message, int batch)
{
    m_lastError = message;
    if (batch == m_contentBatch) {
        m_contentBatch = -1;
        m_loadingContent.clear();
        m_stylePanel->setStatus(tr("The content clip could not be read."));
    }
    const QString text = tr("Could not open %1: %2").arg(QFileInfo(path).fileName(), message);
    statusBar()->showMessage(text);
    if (m_errorBatch != batch || !m_messageBar->isVisible()) {
        m_errorBatch = batch;
        m_messageBar->showMessage(text, MessageBar::Kind::Error);
    }
}

bool MainWindow::showsStyling(int cell) const
{
    for (int row : m_doc.library().rowsIn(cell)) {
        const io::Clip* clip = m_doc.library().at(row).clip.get();
        if (clip == m_contentClip.get() || clip == m_mixClip
            || std::find(m_resultClips.begin(), m_resultClips.end(), clip) != m_resultClips.end())
            return true;
    }
    return false;
}

// File > Open and the recent files: the active viewport, unless it shows the content or a result
// (a clip loaded there would stand among the results under a second title); then the first viewport
// that shows none, else one more viewport; -1 when all twelve show the content and its results.
int MainWindow::cellForOpenedClip()
{
    const int active = m_view->activeCell();
    if (!showsStyling(active))
        return active;
    const int grid = m_doc.options().gridSize();
    for (int c = 0; c < grid; ++c)
        if (!showsStyling(c))
            return c;
    if (grid >= document::ClipLibrary::kMaxCells)
        return -1;
    setGridSize(grid + 1);
    return grid;
}

bool MainWindow::showClipInCell(int row, int cell)
{
    if (row < 0 || row >= m_doc.library().count())
        return false;
    cell = std::clamp(cell, 0, m_doc.options().gridSize() - 1);
    m_doc.library().show(row, cell);
    statusBar()->showMessage(
        tr("Showing %1 in viewport %2").arg(QFileInfo(m_doc.library().at(row).path).fileName()).arg(cell + 1));
    return true;
}

bool MainWindow::removeClip(int row)
{
    if (row < 0 || row >= m_doc.library().count())
        return false;
    const QString name = QFileInfo(m_doc.library().at(row).path).fileName();
    const std::vector<int> cells = m_doc.library().cellsOf(row);
    if (!cells.empty()) {
        QMessageBox box(QMessageBox::Question, tr("Remove Clip"),
            tr("%1 is shown in %n viewport(s). Remove it from the library and the viewports?", nullptr,
                int(cells.size()))
                .arg(name),
            QMessageBox::Yes | QMessageBox::Cancel, this);
        box.setObjectName(QStringLiteral("removeClipQuestion"));
        box.setDefaultButton(QMessageBox::Cancel);
        if (box.exec() != QMessageBox::Yes)
            return false;
    }
    m_doc.library().remove(row);
    statusBar()->showMessage(tr("Removed %1 from the library").arg(name));
    return true;
}

bool MainWindow::setContentRow(int row)
{
    if (row < 0 || row >= m_doc.library().count())
        return false;
    document::WorkspaceState s = m_workspace->state();
    const QString path = QFileInfo(m_doc.library().at(row).path).absoluteFilePath();
    if (s.content == path) { // the same file: this row's clip, restyled
        attachContent(row);
        restyle();
        return true;
    }
    s.content = path;
    m_workspace->edit(s); // applyWorkspace() shows it
    return true;
}

// The content the workspace names: shown when it is in the library, else read (once).
void MainWindow::ensureContent()
{
    const QString want = m_workspace->state().content;
    if (want.isEmpty()) {
        if (m_contentClip) {
            m_stylizer->cancel();
            removeResults();
            m_contentClip.reset();
            m_contentPath.clear();
            m_stylePanel->setContentName(QString());
            showResultsList();
        }
        return;
    }
    if (want == m_contentPath && m_contentClip)
        return;
    for (int row = 0; row < m_doc.library().count(); ++row)
        if (QFileInfo(m_doc.library().at(row).path).absoluteFilePath() == want) {
            attachContent(row);
            return;
        }
    if (m_loadingContent == want)
        return;
    m_loadingContent = want;
    m_contentBatch = m_nextBatch;
    openFiles({ want }, false, 0);
    m_stylePanel->setStatus(tr("Reading %1...").arg(QFileInfo(want).fileName()));
}

void MainWindow::attachContent(int row)
{
    const std::shared_ptr<const io::Clip> clip = m_doc.library().at(row).clip; // rows move below
    if (clip != m_contentClip) {
        m_stylizer->cancel();
        removeResults();
        showResultsList();
    }
    const bool newContent = clip != m_contentClip;
    const int contentRow = m_doc.library().rowOf(clip.get());
    m_contentClip = m_doc.library().at(contentRow).clip;
    m_contentPath = QFileInfo(m_doc.library().at(contentRow).path).absoluteFilePath();
    m_stylePanel->setContentName(QFileInfo(m_contentPath).fileName());
    showStyleLayout();
    if (newContent)
        m_view->frameAll(); // another clip, elsewhere on the floor: the cameras kept only for restyles
}

void MainWindow::restyle()
{
    const document::WorkspaceState& s = m_workspace->state();
    if (!readyToStyle(s.style, true))
        return;
    m_restyleTimer.start();
    m_stylizer->run(s, m_contentPath, m_contentClip); // may finish at once: everything kept
    if (m_stylizer->busy())
        m_stylePanel->setStatus(tr("Restyling..."));
}

// While the strength or towards slider is dragged: the shown samples with the dock's two weights,
// on the runner's live path (not an undo step: the release is). Only a plain set of samples (seed
// + i, none re-rolled) with its results shown and nothing else running updates live; otherwise
// the release restyles.
void MainWindow::restyleLive()
{
    if (m_results.empty() || m_stylizer->busy())
        return;
    document::WorkspaceState s = m_workspace->state();
    s.style.strength = m_stylePanel->strength();
    s.style.towardsWeight = m_stylePanel->towardsWeight();
    if (!readyToStyle(s.style, false))
        return;
    for (std::size_t i = 0; i < s.seeds.size(); ++i)
        if (s.seeds[i] != s.style.seed + i || (i < s.sampleAll.size() && s.sampleAll[i]))
            return;
    if (int(m_results.size()) != s.style.samples)
        return;
    m_restyleTimer.start();
    m_runner->requestLive(document::WorkspaceStylizer::requestFor(
        s.style, m_contentPath, m_contentClip, s.style.seed, s.style.samples, false));
}

// Whether `style` can run on the current content; else says what is missing (and, with `full`,
// fills in a label from before the labels came or starts loading them).
bool MainWindow::readyToStyle(const document::StyleSettings& style, bool full)
{
    const document::WorkspaceState& s = m_workspace->state();
    if (s.content.isEmpty() || !m_contentClip || m_contentPath != s.content) {
        if (full && m_loadingContent.isEmpty())
            m_stylePanel->setStatus(tr("Drop a content clip on the content slot."));
        return false;
    }
    switch (style.source) {
    case document::StyleSettings::Source::Reference:
        if (style.references.isEmpty()) {
            if (full)
                m_stylizer->cancel();
            m_stylePanel->setStatus(tr("Drop reference clips or a folder on the reference slot."));
            return false;
        }
        if (style.interpolate && style.towardsReferences.isEmpty()) {
            if (full)
                m_stylizer->cancel();
            m_stylePanel->setStatus(tr("Drop the second reference clips on the 'Towards' slot."));
            return false;
        }
        break;
    case document::StyleSettings::Source::Label:
        if (style.label.isEmpty()) {
            if (!full)
                return false;
            if (!m_runner->labels().isEmpty()) { // a state from before the labels came (undone to)
                document::WorkspaceState filled = s;
                filled.style.label = m_runner->labels().front();
                m_workspace->amend(filled); // comes back here
                return false;
            }
            m_stylePanel->setStatus(tr("Loading the style labels..."));
            if (!m_preloaded) {
                m_preloaded = true;
                m_runner->preload();
            }
            return false; // labelsReady fills the list and comes back here
        }
        if (style.interpolate && style.towardsLabel.isEmpty()) {
            m_stylePanel->setStatus(tr("Choose the second label to interpolate towards."));
            return false;
        }
        break;
    case document::StyleSettings::Source::Prior: break;
    }
    return true;
}

bool MainWindow::restyling() const
{
    return m_stylizer->busy() || m_runner->busy() || !m_loadingContent.isEmpty();
}

void MainWindow::onStylized(const document::WorkspaceResults& results, double seconds)
{
    // After a drag the release's samples take the live ones' places (favourites stay).
    const bool inPlace = m_liveShown && sameFavourites(results.favourites) && replaceResults(results.samples);
    m_liveShown = false;
    if (!inPlace) {
        m_sync->hold(); // the view sees the new results in place of the old, not an empty grid between
        removeResults();
        m_results = results.samples;
        m_favouriteResults = results.favourites;
        for (const std::vector<document::StylizeResult>* list : { &m_results, &m_favouriteResults })
            for (const document::StylizeResult& r : *list) {
                m_doc.library().add(r.clip);
                m_resultClips.push_back(r.clip.clip.get());
            }
        m_mixPanel->setSampleCount(int(m_results.size()));
        m_mixPanel->setFavouriteCount(int(m_favouriteResults.size()));
        updateMix(false);
        showStyleLayout();
        m_sync->release();
    }
    showResultsList();
    std::vector<document::StylizeResult> marked = m_results;
    marked.insert(marked.end(), m_favouriteResults.begin(), m_favouriteResults.end());
    m_styleMap->setResults(marked);
    m_lastRestyleSeconds = m_restyleTimer.isValid() ? double(m_restyleTimer.nsecsElapsed()) * 1e-9 : seconds;
    const QString text = tr("%n sample(s) in %1 s (stylizer %2 s)", nullptr, int(m_results.size()))
                             .arg(m_lastRestyleSeconds, 0, 'f', 2)
                             .arg(seconds, 0, 'f', 2);
    m_stylePanel->setStatus(text);
    statusBar()->showMessage(text);
    // A success after a failure (a refused drop, a failed restyle): the newest action worked.
    if (m_messageBar->isVisible() && m_messageBar->kind() == MessageBar::Kind::Error)
        m_messageBar->hide();
}

void MainWindow::onLiveUpdated(int, const std::vector<document::StylizeResult>& results, double seconds)
{
    if (!replaceResults(results))
        return; // the shown samples changed meanwhile: the release restyles
    m_liveShown = true;
    ++m_liveUpdatesShown;
    m_lastRestyleSeconds = m_restyleTimer.isValid() ? double(m_restyleTimer.nsecsElapsed()) * 1e-9 : seconds;
    m_stylePanel->setStatus(
        tr("Live: %n sample(s) in %1 ms", nullptr, int(results.size())).arg(seconds * 1000, 0, 'f', 0));
}

bool MainWindow::sameFavourites(const std::vector<document::StylizeResult>& favourites) const
{
    if (favourites.size() != m_favouriteResults.size())
        return false;
    for (std::size_t i = 0; i < favourites.size(); ++i)
        if (favourites[i].clip.clip != m_favouriteResults[i].clip.clip)
            return false;
    return true;
}

// The samples are the first entries of m_resultClips, the favourites after them.
bool MainWindow::replaceResults(const std::vector<document::StylizeResult>& results)
{
    if (results.empty() || results.size() != m_results.size() || m_resultClips.size() < results.size())
        return false;
    document::ClipLibrary& library = m_doc.library();
    for (std::size_t i = 0; i < results.size(); ++i)
        if (library.rowOf(m_resultClips[i]) < 0)
            return false;
    for (std::size_t i = 0; i < results.size(); ++i) {
        const int row = library.rowOf(m_resultClips[i]);
        library.replace(row, results[i].clip);
        m_resultClips[i] = results[i].clip.clip.get();
    }
    m_results = results;
    replaceMix();
    return true;
}

void MainWindow::removeResults()
{
    for (const io::Clip* clip : m_resultClips) {
        const int row = m_doc.library().rowOf(clip);
        if (row >= 0)
            m_doc.library().remove(row);
    }
    m_resultClips.clear();
    m_results.clear();
    m_favouriteResults.clear();
    m_liveShown = false;
    removeMix();
}

// The content in viewport 1 and the results in the next ones, the grid grown to fit (at most 9).
void MainWindow::showStyleLayout()
{
    document::ClipLibrary& library = m_doc.library();
    const int contentRow = library.rowOf(m_contentClip.get());
    if (contentRow < 0)
        return;
    std::vector<const io::Clip*> shown = m_resultClips;
    if (m_mixClip)
        shown.push_back(m_mixClip); // after the samples
    std::vector<int> rows;
    for (const io::Clip* clip : shown)
        rows.push_back(library.rowOf(clip));
    const bool following = m_doc.options().followRoot();
    m_doc.showComparison(contentRow, rows);
    if (m_doc.options().followRoot() != following) { // the figures where they are, once shown
        if (m_sync->held())
            m_frameWhenSynced = true;
        else
            m_view->frameAll();
    }
}

void MainWindow::removeMix()
{
    if (m_mixClip) {
        const int row = m_doc.library().rowOf(m_mixClip);
        if (row >= 0)
            m_doc.library().remove(row);
    }
    m_mixClip = nullptr;
    m_mix.reset();
}

// The dock's choice as the workspace's next state (one undo step); applyWorkspace() remakes the mix.
void MainWindow::onMixEdited()
{
    if (m_applying)
        return;
    document::WorkspaceState s = m_workspace->state();
    s.mix = m_mixPanel->bodyMix();
    m_workspace->edit(s);
}

// The mix made again from the shown results, in its own viewport (live updates: no new layout).
void MainWindow::replaceMix()
{
    const document::BodyMix& mix = m_workspace->state().mix;
    const int row = m_mixClip ? m_doc.library().rowOf(m_mixClip) : -1;
    if (row < 0 || !mix.enabled || !m_contentClip)
        return;
    Result<document::StylizeResult> r = m_mixer.mix(m_contentPath, m_contentClip, m_results, mix, m_favouriteResults);
    if (!r)
        return; // the release's full update says why
    m_mix = std::move(r).value();
    m_doc.library().replace(row, m_mix->clip);
    m_mixClip = m_mix->clip.clip.get();
}

void MainWindow::updateMix(bool relayout)
{
    removeMix();
    const document::BodyMix& mix = m_workspace->state().mix;
    m_mixPanel->setStatus(QString());
    if (mix.enabled && m_contentClip) {
        Result<document::StylizeResult> r
            = m_mixer.mix(m_contentPath, m_contentClip, m_results, mix, m_favouriteResults);
        if (r) {
            m_mix = std::move(r).value();
            m_doc.library().add(m_mix->clip);
            m_mixClip = m_mix->clip.clip.get();
        } else {
            m_mixPanel->setStatus(document::printable(toDisplayString(r.error())));
        }
    }
    if (relayout)
        showStyleLayout();
}

std::vector<const document::StylizeResult*> MainWindow::exportableResults() const
{
    std::vector<const document::StylizeResult*> out;
    for (const std::vector<document::StylizeResult>* list : { &m_results, &m_favouriteResults })
        for (const document::StylizeResult& r : *list)
            out.push_back(&r);
    if (m_mix)
        out.push_back(&*m_mix);
    return out;
}

bool MainWindow::exportResults(const QString& dir, const QString& extension, const std::vector<int>& which)
{
    const std::vector<const document::StylizeResult*> all = exportableResults();
    std::vector<const document::StylizeResult*> chosen;
    if (which.empty())
        chosen = all;
    for (int i : which)
        if (i >= 0 && i < int(all.size()))
            chosen.push_back(all[std::size_t(i)]);
    if (chosen.empty())
        return false;
    // A favourite of a shown sample is the same result under the same name: written once. Two
    // different results that would share a name (another strength, the clean-up) get _2, _3, ...
    std::vector<std::filesystem::path> paths;
    std::vector<const document::StylizeResult*> written;
    int sameAsAnother = 0;
    QStringList existing;
    const std::filesystem::path folder(QFile::encodeName(dir).toStdString());
    for (const document::StylizeResult* r : chosen) {
        const QString ext = extension.isEmpty() ? r->extension : extension;
        std::filesystem::path path = folder / QFile::encodeName(r->fileStem + ext).toStdString();
        const auto taken = std::find(paths.begin(), paths.end(), path);
        if (taken != paths.end()) {
            const document::StylizeResult* other = written[std::size_t(taken - paths.begin())];
            if (other->clip.identity == r->clip.identity && other->clip.clip->frameCount == r->clip.clip->frameCount) {
                ++sameAsAnother;
                continue;
            }
            for (int n = 2; std::find(paths.begin(), paths.end(), path) != paths.end(); ++n)
                path = folder / QFile::encodeName(r->fileStem + QStringLiteral("_%1").arg(n) + ext).toStdString();
        }
        paths.push_back(path);
        written.push_back(r);
        if (std::filesystem::exists(paths.back()))
            existing << QString::fromStdString(paths.back().filename().string());
    }
    chosen = written;
    if (!existing.isEmpty()) {
        QMessageBox box(QMessageBox::Question, tr("Export Results"),
            tr("%n file(s) already exist in %1:\n%2\nOverwrite them?", nullptr, int(existing.size()))
                .arg(dir, existing.join(QLatin1Char('\n'))),
            QMessageBox::Yes | QMessageBox::Cancel, this);
        box.setObjectName(QStringLiteral("overwriteResultsQuestion"));
        box.setDefaultButton(QMessageBox::Cancel);
        if (box.exec() != QMessageBox::Yes)
            return false;
    }
    std::error_code ec;
    std::filesystem::create_directories(folder, ec);
    QStringList formats;
    for (std::size_t i = 0; i < chosen.size(); ++i) {
        io::Clip clip = *chosen[i]->clip.clip;
        clip.sourcePath = m_contentClip ? m_contentClip->sourcePath : std::filesystem::path();
        if (Status st = io::writeClip(clip, paths[i]); !st) { // through a temporary: atomic
            const QString message = document::printable(toDisplayString(st.error()));
            m_messageBar->showMessage(tr("Export failed: %1").arg(message), MessageBar::Kind::Error);
            statusBar()->showMessage(tr("Export failed after %n file(s): %1", nullptr, int(i)).arg(message));
            return false;
        }
        const std::string_view name = io::toString(io::formatFromPath(paths[i]));
        const QString format = QString::fromUtf8(name.data(), qsizetype(name.size()));
        if (!formats.contains(format))
            formats << format;
    }
    QString text
        = tr("Wrote %n file(s) as %1 to %2", nullptr, int(paths.size())).arg(formats.join(QStringLiteral(", ")), dir);
    if (sameAsAnother > 0)
        text += tr(" (%n favourite(s) the same as a sample, written once)", nullptr, sameAsAnother);
    statusBar()->showMessage(text);
    return true;
}

void MainWindow::onExportTriggered()
{
    openExportDialog(false);
}

void MainWindow::openExportDialog(bool activeOnly)
{
    const std::vector<const document::StylizeResult*> results = exportableResults();
    if (results.empty()) {
        statusBar()->showMessage(tr("No results to export: drop a content clip on the style panel first."));
        return;
    }
    int active = -1;
    if (activeOnly) {
        for (int row : m_doc.library().rowsIn(m_view->activeCell()))
            for (std::size_t i = 0; i < results.size(); ++i)
                if (results[i]->clip.clip == m_doc.library().at(row).clip)
                    active = int(i);
        if (active < 0) {
            statusBar()->showMessage(tr("Viewport %1 shows no result to export.").arg(m_view->activeCell() + 1));
            return;
        }
    }
    std::vector<ExportDialog::Item> items;
    for (std::size_t i = 0; i < results.size(); ++i)
        items.push_back({ results[i]->clip.path, results[i]->fileStem, !activeOnly || int(i) == active });
    QSettings settings;
    ExportDialog dialog(items,
        settings.value(QStringLiteral("lastExportFormat"), results.front()->extension).toString(),
        settings.value(QStringLiteral("lastExportDir")).toString(), this);
    if (dialog.exec() != QDialog::Accepted)
        return;
    settings.setValue(QStringLiteral("lastExportDir"), dialog.folder());
    settings.setValue(QStringLiteral("lastExportFormat"), dialog.extension());
    exportResults(dialog.folder(), dialog.extension(), dialog.checkedItems());
}

QStringList MainWindow::recentFiles() const
{
    return QSettings().value(kRecentFilesKey).toStringList();
}

// After the view shows the document's clips: the timeline's contact rows, the properties, the status.
void MainWindow::onViewSynced()
{
    std::vector<ContactRow> rows;
    for (int row : m_sync->viewOrder()) {
        const document::LibraryClip& clip = m_doc.library().at(row);
        rows.push_back({ render::clipColour(clip.colourIndex), clip.clip->frameTime, clip.analysis->leftContact(),
            clip.analysis->rightContact() });
    }
    m_timeline->setContacts(std::move(rows));
    if (m_frameWhenSynced) {
        m_frameWhenSynced = false;
        m_view->frameAll();
    }
    showProperties();
    showActiveCell();
}

void MainWindow::applyOptions()
{
    const document::ViewOptions& o = m_doc.options();
    // The view follows the options through m_sync; here the menus and the status follow them.
    if (o.gridSize() != m_shownGrid) {
        m_shownGrid = o.gridSize();
        if (const int hidden = m_doc.hiddenShowings(); hidden > 0)
            statusBar()->showMessage(tr(
                "%n clip(s) in viewports beyond the grid are kept; grow the grid to see them again", nullptr, hidden));
    }
    const QSignalBlocker b1(m_linkAction), b2(m_followAction), b3(m_inPlaceAction), b4(m_trajectoryAction),
        b5(m_contactsAction), b6(m_halfResAction);
    m_linkAction->setChecked(o.linkedCameras());
    m_followAction->setChecked(o.followRoot());
    m_inPlaceAction->setChecked(o.inPlace());
    m_trajectoryAction->setChecked(o.trajectoryVisible());
    m_contactsAction->setChecked(o.contactsVisible());
    m_halfResAction->setChecked(o.halfResolutionWhilePlaying());
    for (std::size_t i = 0; i < m_gridActions.size(); ++i)
        m_gridActions[i]->setChecked(int(i) + 1 == o.gridSize());
    showActiveCell();
}

void MainWindow::showProperties()
{
    const int row = m_clipList->currentRow();
    if (row < 0 || row >= m_doc.library().count()) {
        for (QLabel* l : m_propertyValues)
            l->setText(QStringLiteral("-"));
        return;
    }
    const document::LibraryClip& c = m_doc.library().at(row);
    const io::Clip& clip = *c.clip;
    QStringList cells;
    for (int cell : m_doc.library().cellsOf(row))
        cells << (cell < m_doc.options().gridSize() ? QString::number(cell + 1) : tr("%1 (hidden)").arg(cell + 1));
    const QString values[] = {
        QFileInfo(c.path).fileName(),
        clip.sourceFormat.empty() ? QFileInfo(c.path).suffix().toUpper() : QString::fromStdString(clip.sourceFormat),
        QString::number(clip.skeleton.jointCountWithoutEndSites()),
        QString::number(clip.frameCount),
        tr("%1 fps").arg(clip.fps(), 0, 'g', 5),
        tr("%1 s").arg(clip.duration(), 0, 'f', 3),
        c.unitName,
        cells.isEmpty() ? tr("none") : cells.join(QStringLiteral(", ")),
        QFileInfo(c.path).absoluteFilePath(),
    };
    for (std::size_t i = 0; i < m_propertyValues.size(); ++i)
        m_propertyValues[i]->setText(values[i]);
}

void MainWindow::showActiveCell()
{
    const int cell = m_view->activeCell();
    m_cellLabel->setText(
        tr("Viewport %1 of %2 (%3 clips)").arg(cell + 1).arg(m_view->gridSize()).arg(m_view->cellClipCount(cell)));
}

bool MainWindow::acceptsDrop(const QMimeData* mime) const
{
    return mime && (mime->hasFormat(QString::fromLatin1(kClipMimeType)) || !localFiles(mime).isEmpty());
}

void MainWindow::dropOnCell(const QMimeData* mime, int cell)
{
    if (cell < 0)
        cell = m_view->activeCell();
    m_view->setActiveCell(cell);
    if (mime->hasFormat(QString::fromLatin1(kClipMimeType))) {
        bool ok = false;
        const int row = mime->data(QString::fromLatin1(kClipMimeType)).toInt(&ok);
        if (ok && showClipInCell(row, cell))
            return;
    }
    openFiles(localFiles(mime), false, cell);
}

// Drops always copy: a Move would make a dragging clip library delete its row.
void MainWindow::dragEnterEvent(QDragEnterEvent* event)
{
    if (acceptsDrop(event->mimeData())) {
        event->setDropAction(Qt::CopyAction);
        event->accept();
    }
}

void MainWindow::dragMoveEvent(QDragMoveEvent* event)
{
    if (acceptsDrop(event->mimeData())) {
        event->setDropAction(Qt::CopyAction);
        event->accept();
    }
}

void MainWindow::dropEvent(QDropEvent* event)
{
    if (!acceptsDrop(event->mimeData()))
        return;
    event->setDropAction(Qt::CopyAction);
    event->accept();
    // A drop outside the viewports (docks, timeline) goes to the active viewport.
    dropOnCell(event->mimeData(), -1);
}

bool MainWindow::eventFilter(QObject* watched, QEvent* event)
{
    if (watched == m_view) {
        switch (event->type()) {
        case QEvent::DragEnter:
        case QEvent::DragMove: {
            auto* e = static_cast<QDragMoveEvent*>(event);
            if (acceptsDrop(e->mimeData())) {
                e->setDropAction(Qt::CopyAction);
                e->accept();
                const int cell = m_view->cellAt(e->position().toPoint());
                if (cell >= 0)
                    m_view->setActiveCell(cell); // shows where the clip will land
            } else {
                e->ignore();
            }
            return true;
        }
        case QEvent::Drop: {
            auto* e = static_cast<QDropEvent*>(event);
            if (!acceptsDrop(e->mimeData())) {
                e->ignore();
                return true;
            }
            e->setDropAction(Qt::CopyAction);
            e->accept();
            dropOnCell(e->mimeData(), m_view->cellAt(e->position().toPoint()));
            return true;
        }
        // A result's menu on a right click that did not drag (a right drag zooms), or the menu key.
        case QEvent::MouseButtonPress: {
            auto* e = static_cast<QMouseEvent*>(event);
            if (e->button() == Qt::RightButton)
                m_rightPress = e->position().toPoint();
            break;
        }
        case QEvent::MouseButtonRelease: {
            auto* e = static_cast<QMouseEvent*>(event);
            if (e->button() == Qt::RightButton
                && (e->position().toPoint() - m_rightPress).manhattanLength() <= QApplication::startDragDistance())
                showResultMenu(m_view->cellAt(e->position().toPoint()), e->globalPosition().toPoint());
            break;
        }
        case QEvent::ContextMenu: {
            auto* e = static_cast<QContextMenuEvent*>(event);
            if (e->reason() == QContextMenuEvent::Keyboard)
                showResultMenu(m_view->activeCell(), m_view->mapToGlobal(m_view->rect().center()));
            return true;
        }
        default: break;
        }
    }
    return QMainWindow::eventFilter(watched, event);
}

void MainWindow::keyPressEvent(QKeyEvent* event)
{
    if (m_timeline->handleKey(event)) {
        event->accept();
        return;
    }
    QMainWindow::keyPressEvent(event);
}

void MainWindow::showEvent(QShowEvent* event)
{
    if (!m_preloaded) {
        m_preloaded = true;
        m_runner->preload(); // the style labels, off the GUI thread
        if (m_offerRestore)
            QTimer::singleShot(0, this, &MainWindow::offerAutosaveRestore); // once the window is up
    }
    QMainWindow::showEvent(event);
}

void MainWindow::closeEvent(QCloseEvent* event)
{
    if (!maybeKeepChanges()) {
        event->ignore();
        return;
    }
    saveSettings();
    QMainWindow::closeEvent(event);
}

void MainWindow::onOpenTriggered()
{
    QSettings settings;
    const QStringList files
        = QFileDialog::getOpenFileNames(this, tr("Open Clips"), settings.value(kLastDirKey).toString(),
            tr("Motion clips (*.bvh *.fbx *.gltf *.glb *.dae);;BVH (*.bvh);;All files (*)"));
    if (files.isEmpty())
        return;
    settings.setValue(kLastDirKey, QFileInfo(files.front()).absolutePath());
    openFiles(files);
}

void MainWindow::addRecentFile(const QString& path)
{
    const QString absolute = QFileInfo(path).absoluteFilePath();
    QSettings settings;
    QStringList files = settings.value(kRecentFilesKey).toStringList();
    files.removeAll(absolute);
    files.prepend(absolute);
    while (files.size() > kMaxRecentFiles)
        files.removeLast();
    settings.setValue(kRecentFilesKey, files);
    rebuildRecentMenu();
}

void MainWindow::rebuildRecentMenu()
{
    m_recentMenu->clear();
    const QStringList files = recentFiles();
    for (int i = 0; i < files.size(); ++i) {
        const QString path = files[i];
        const QString text = QStringLiteral("&%1 %2").arg((i + 1) % 10).arg(QFileInfo(path).fileName());
        QAction* a = m_recentMenu->addAction(text);
        a->setToolTip(path);
        connect(a, &QAction::triggered, this, [this, path] { openFile(path); });
    }
    if (!files.isEmpty()) {
        m_recentMenu->addSeparator();
        m_recentMenu->addAction(tr("&Clear List"), this, [this] {
            QSettings().remove(kRecentFilesKey);
            rebuildRecentMenu();
        });
    }
    m_recentMenu->setEnabled(!files.isEmpty());
}

// Kept between runs: the window, the grid, the overlays, looping and the render option. Speed,
// Follow root, Link cameras and In place start fresh each run (they changed what a new session
// showed without saying so); the command line overrides what is restored.
void MainWindow::restoreSettings()
{
    QSettings s;
    if (s.contains(kGeometryKey))
        restoreGeometry(s.value(kGeometryKey).toByteArray());
    if (s.contains(kStateKey))
        restoreState(s.value(kStateKey).toByteArray());
    document::ViewOptions& o = m_doc.options();
    o.setGridSize(s.value(kGridKey, 1).toInt());
    o.setTrajectoryVisible(s.value(kTrajectoryKey, true).toBool());
    o.setContactsVisible(s.value(kContactsKey, true).toBool());
    o.setHalfResolutionWhilePlaying(s.value(kFastKey, false).toBool());
    m_doc.clock().setLoop(s.value(kLoopKey, true).toBool());
}

void MainWindow::saveSettings() const
{
    QSettings s;
    const document::ViewOptions& o = m_doc.options();
    s.setValue(kGeometryKey, saveGeometry());
    s.setValue(kStateKey, saveState());
    s.setValue(kGridKey, o.gridSize());
    s.setValue(kTrajectoryKey, o.trajectoryVisible());
    s.setValue(kContactsKey, o.contactsVisible());
    s.setValue(kFastKey, o.halfResolutionWhilePlaying());
    s.setValue(kLoopKey, m_doc.clock().loop());
}

QStringList MainWindow::localFiles(const QMimeData* mime)
{
    QStringList out;
    if (!mime || !mime->hasUrls())
        return out;
    for (const QUrl& url : mime->urls())
        if (url.isLocalFile())
            out << url.toLocalFile();
    return out;
}

} // namespace ms::widgets
