// MainWindow (main_window.h): the layout, opening clips, the panels that follow the view, drops and
// keys, the settings. The project side is main_window_project.cpp; the styling, style_controller.cpp.

#include "widgets/main_window.h"

#include "render/palette.h"
#include "render/scene_view.h"
#include "widgets/about_dialog.h"
#include "widgets/library_panel.h"
#include "widgets/message_bar.h"
#include "widgets/mix_panel.h"
#include "widgets/results_panel.h"
#include "widgets/session/clip_loader.h"
#include "widgets/session/workspace.h"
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

#include <algorithm>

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

// A dock named `name` holding a new Panel(args..., dock), which `panel` then points to.
template <class Panel, class... Args>
QDockWidget* dockWith(QMainWindow* window, const QString& title, const char* name, Panel*& panel, Args&... args)
{
    auto* dock = new QDockWidget(title, window);
    dock->setObjectName(QString::fromLatin1(name));
    panel = new Panel(args..., dock);
    dock->setWidget(panel);
    return dock;
}

QStringList localFiles(const QMimeData* mime)
{
    QStringList out;
    if (!mime || !mime->hasUrls())
        return out;
    for (const QUrl& url : mime->urls())
        if (url.isLocalFile())
            out << url.toLocalFile();
    return out;
}

} // namespace

MainWindow::MainWindow(QWidget* parent)
    : QMainWindow(parent)
{
    setWindowTitle(tr("MotionStyle Studio"));
    setAcceptDrops(true);
    // A first start fills most of the screen, and the docks are sized against that width (a
    // 1366x768 laptop gets the whole screen, the viewports what the docks leave).
    const QSize screenSize = screen()->availableGeometry().size();
    resize(std::min(1600, screenSize.width()), std::min(1000, screenSize.height()));
    m_loader = new session::ClipLoader(this);
    buildCentre();
    m_sync = new ViewSync(m_doc, *m_view, this); // document -> view
    const std::vector<QDockWidget*> docks = buildDocks();
    m_styling = new StyleController(
        m_doc, *m_view, *m_sync,
        { m_stylePanel, m_resultsPanel, m_mixPanel, m_styleMap, m_messageBar, statusBar(), this },
        [this](const QString& path) { return openFiles({ path }, false, 0); }, this);
    buildMenus(docks);
    buildProjectMenus();

    // The view and the panels that follow it.
    connect(m_sync, &ViewSync::synced, this, &MainWindow::onViewSynced);
    connect(&m_doc.library(), &session::ClipLibrary::dataChanged, this, &MainWindow::showProperties);
    connect(&m_doc.options(), &session::ViewOptions::changed, this, &MainWindow::applyOptions);
    connect(m_view, &render::SceneView::activeCellChanged, this, &MainWindow::showActiveCell);
    // Loading.
    connect(m_loader, &session::ClipLoader::started, this, [this](const QString& path, qint64 bytes) {
        if (bytes < kBigFile)
            return;
        m_progress->show();
        statusBar()->showMessage(tr("Loading %1 (%2 MB)...").arg(QFileInfo(path).fileName()).arg(bytes >> 20));
    });
    connect(m_loader, &session::ClipLoader::loaded, this, &MainWindow::onLoaded);
    connect(m_loader, &session::ClipLoader::failed, this,
        [this](const QString& path, const QString& message, int, int batch) { onLoadFailed(path, message, batch); });
    connect(m_loader, &session::ClipLoader::idle, m_progress, &QWidget::hide);

    restoreSettings();
    applyOptions();
    showActiveCell();
    updateTitle();
}

MainWindow::~MainWindow() = default;

// Centre: the message bar, the viewports and the timeline; the status bar's load bar and viewport.
void MainWindow::buildCentre()
{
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

    m_cellLabel = new QLabel(this);
    m_progress = new QProgressBar(this);
    m_progress->setObjectName(QStringLiteral("loadProgress"));
    m_progress->setRange(0, 0); // busy: the readers report no progress of their own
    m_progress->setMaximumWidth(160);
    m_progress->hide();
    statusBar()->addPermanentWidget(m_progress);
    statusBar()->addPermanentWidget(m_cellLabel);
    statusBar()->showMessage(tr("Open or drop a BVH, FBX or glTF clip."));
}

// Left: the clip library over the style map, the properties a tab beside the library. Right: the
// style dock over the results, the body mix a tab beside them. Sized for a 1366x768 screen.
std::vector<QDockWidget*> MainWindow::buildDocks()
{
    QDockWidget* library = dockWith(this, tr("Clip Library"), "clipDock", m_clipList, m_doc.library());
    addDockWidget(Qt::LeftDockWidgetArea, library);
    connect(m_clipList->selectionModel(), &QItemSelectionModel::currentRowChanged, this, &MainWindow::showProperties);
    connect(
        m_clipList, &LibraryPanel::showRequested, this, [this](int row) { showClipInCell(row, m_view->activeCell()); });
    connect(m_clipList, &LibraryPanel::removeRequested, this, &MainWindow::removeClip);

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
    QDockWidget* styleDock = dockWith(this, tr("Style"), "styleDock", m_stylePanel);
    addDockWidget(Qt::RightDockWidgetArea, styleDock);
    // Results: the samples and favourites, each with its actions.
    QDockWidget* resultsDock = dockWith(this, tr("Results"), "resultsDock", m_resultsPanel);
    addDockWidget(Qt::RightDockWidgetArea, resultsDock);
    // Body mix: upper body from one result, lower body from another, one more result in the grid.
    QDockWidget* mixDock = dockWith(this, tr("Body Mix"), "mixDock", m_mixPanel);
    addDockWidget(Qt::RightDockWidgetArea, mixDock);
    // Stacked in one column the four docks leave the results list two rows; the mix is a tab beside it.
    tabifyDockWidget(resultsDock, mixDock);
    resultsDock->raise();

    // Style map: the t-SNE map of a library folder; clicking a clip makes it the style reference.
    QDockWidget* mapDock = dockWith(this, tr("Style Map"), "styleMapDock", m_styleMap);
    // Below the library on the left, as wide as the left column: on a 1366x768 screen the right
    // column holds the style dock and the results, and the map keeps about 340x300 pixels.
    addDockWidget(Qt::LeftDockWidgetArea, mapDock);
    splitDockWidget(library, mapDock, Qt::Vertical);
    // The properties are a tab beside the library, tabbed only now: a dock split from a tabbed one
    // would become another tab instead of the map below.
    tabifyDockWidget(library, propertiesDock);
    library->raise();
    resizeDocks({ library, mapDock }, { 200, 420 }, Qt::Vertical);
    resizeDocks({ library, styleDock }, { 340, 330 }, Qt::Horizontal);
    return { library, propertiesDock, styleDock, mixDock, resultsDock, mapDock };
}

void MainWindow::buildMenus(const std::vector<QDockWidget*>& docks)
{
    session::Clock& clock = m_doc.clock();
    session::ViewOptions& options = m_doc.options();
    auto addToggle = [&](QMenu* menu, const QString& text, const char* name, auto slot) {
        QAction* a = menu->addAction(text);
        a->setObjectName(QString::fromLatin1(name));
        a->setCheckable(true);
        connect(a, &QAction::toggled, this, slot);
        return a;
    };
    // A view option's action: sets it, and is checked from it (applyOptions()).
    auto addOption = [&](QMenu* menu, const QString& text, const char* name, bool (session::ViewOptions::*get)() const,
                         void (session::ViewOptions::*set)(bool)) {
        QAction* a = addToggle(menu, text, name, [&options, set](bool on) { (options.*set)(on); });
        m_optionActions.emplace_back(a, get);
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
    QAction* exportResults
        = file->addAction(tr("&Export Results..."), m_styling, [this] { m_styling->openExportDialog(false); });
    exportResults->setObjectName(QStringLiteral("exportResultsAction"));
    QAction* exportThis
        = file->addAction(tr("Export &This Result..."), m_styling, [this] { m_styling->openExportDialog(true); });
    exportThis->setObjectName(QStringLiteral("exportThisResultAction"));
    file->addSeparator();
    QAction* quit = file->addAction(tr("&Quit"), this, &QWidget::close);
    quit->setShortcut(QKeySequence::Quit);

    QMenu* view = menuBar()->addMenu(tr("&View"));
    QAction* frameAll = view->addAction(tr("&Frame All\tF"), m_view, &render::SceneView::frameAll);
    frameAll->setShortcuts({ QKeySequence(Qt::Key_F), QKeySequence(Qt::Key_Home) });
    QMenu* grid = view->addMenu(tr("&Grid"));
    auto* gridGroup = new QActionGroup(this);
    for (int n = 1; n <= session::ViewOptions::kMaxCells; ++n) {
        QAction* a = grid->addAction(tr("%1 viewport(s)").arg(n), this, [this, n] { setGridSize(n); });
        a->setCheckable(true);
        if (n <= 9)
            a->setShortcut(QKeySequence(Qt::CTRL | Qt::Key(Qt::Key_0 + n)));
        gridGroup->addAction(a);
        m_gridActions.push_back(a);
    }
    using Options = session::ViewOptions;
    addOption(view, tr("&Link Cameras"), "linkAction", &Options::linkedCameras, &Options::setLinkedCameras);
    addOption(view, tr("F&ollow Root"), "followAction", &Options::followRoot, &Options::setFollowRoot);
    addOption(view, tr("&In Place"), "inPlaceAction", &Options::inPlace, &Options::setInPlace);
    addOption(
        view, tr("Root &Trajectory"), "trajectoryAction", &Options::trajectoryVisible, &Options::setTrajectoryVisible);
    addOption(view, tr("Foot &Contacts"), "contactsAction", &Options::contactsVisible, &Options::setContactsVisible);
    view->addSeparator();
    for (QDockWidget* dock : docks)
        view->addAction(dock->toggleViewAction());

    // Playback. Space is a window shortcut, so it works whichever widget has the focus (the library
    // too); the arrows stay with widgets that use them (the library's rows) and reach the timeline
    // through keyPressEvent otherwise.
    QMenu* playback = menuBar()->addMenu(tr("&Playback"));
    QAction* play = playback->addAction(tr("Play / Pause"), &clock, &session::Clock::togglePlay);
    play->setObjectName(QStringLiteral("playAction"));
    play->setShortcut(QKeySequence(Qt::Key_Space));
    play->setShortcutContext(Qt::WindowShortcut);
    playback->addAction(tr("Next Frame\tRight"), &clock, [&clock] { clock.step(1); });
    playback->addAction(tr("Previous Frame\tLeft"), &clock, [&clock] { clock.step(-1); });
    playback->addAction(tr("10 Frames Forward\tUp"), &clock, [&clock] { clock.step(10); });
    playback->addAction(tr("10 Frames Back\tDown"), &clock, [&clock] { clock.step(-10); });
    playback->addAction(tr("First Frame"), &clock, [&clock] { clock.seek(0.0); });
    playback->addAction(tr("Last Frame\tEnd"), &clock, [&clock] { clock.seek(clock.duration()); });
    QAction* loop = addToggle(playback, tr("&Loop"), "loopAction", [&clock](bool on) { clock.setLoop(on); });
    connect(&clock, &session::Clock::loopChanged, loop, &QAction::setChecked);
    loop->setChecked(clock.loop());
    addOption(playback, tr("&Half Resolution While Playing"), "fastPlaybackAction",
        &Options::halfResolutionWhilePlaying, &Options::setHalfResolutionWhilePlaying)
        ->setToolTip(tr("Render a quarter of the pixels during playback (the paused frame is full resolution)"));
    QMenu* speed = playback->addMenu(tr("&Speed"));
    speed->setObjectName(QStringLiteral("speedMenu"));
    auto* speedGroup = new QActionGroup(this);
    std::vector<QAction*> speeds;
    for (double s : session::Clock::kSpeeds) {
        QAction* a = speed->addAction(QStringLiteral("%1x").arg(s), &clock, [&clock, s] { clock.setSpeed(s); });
        a->setCheckable(true);
        a->setData(s);
        speedGroup->addAction(a);
        speeds.push_back(a);
    }
    auto showSpeed = [speeds](double s) {
        for (QAction* a : speeds)
            a->setChecked(a->data().toDouble() == s);
    };
    connect(&clock, &session::Clock::speedChanged, this, showSpeed);
    showSpeed(clock.speed());

    QMenu* help = menuBar()->addMenu(tr("&Help"));
    QAction* keys = help->addAction(tr("&Keyboard Shortcuts"), this, [this] { showShortcutsDialog(this); });
    keys->setObjectName(QStringLiteral("shortcutsAction"));
    keys->setShortcut(QKeySequence(Qt::Key_F1));
    help->addAction(tr("&About MotionStyle"), this, [this] { showAboutDialog(this); })
        ->setObjectName(QStringLiteral("aboutAction"));
    rebuildRecentMenu();
}

void MainWindow::startStyling(const StyleController::Start& options)
{
    if (options.content.isEmpty())
        return;
    m_offerRestore = false;
    m_styling->start(options);
}

void MainWindow::start(const StartOptions& options)
{
    if (options.grid > 0)
        setGridSize(options.grid);
    QStringList clips = options.clips;
    for (int i = clips.size() - 1; i >= 0; --i)
        if (QFileInfo(clips[i]).suffix() == QLatin1String(session::kProjectSuffix)) {
            m_offerRestore = false; // the project asked for wins over an autosave
            openProject(clips.takeAt(i));
        }
    openFiles(clips, /*distribute=*/m_doc.options().gridSize() > 1);
    if (options.frame > 0 && !options.clips.isEmpty())
        connect(
            m_loader, &session::ClipLoader::idle, this,
            [this, frame = options.frame] { m_doc.clock().seekFrame(frame); }, Qt::SingleShotConnection);
}

void MainWindow::setGridSize(int cells)
{
    m_doc.options().setGridSize(cells);
}

// --- Opening clips -------------------------------------------------------------------------------

int MainWindow::openFiles(const QStringList& paths, bool distribute, int cell)
{
    const int batch = m_nextBatch++;
    for (int i = 0; i < paths.size(); ++i)
        m_loader->load(paths[i], distribute ? i % m_doc.options().gridSize() : cell, batch);
    return batch;
}

int MainWindow::pendingLoads() const
{
    return m_loader->pending();
}

void MainWindow::onLoaded(const session::LibraryClip& clip, int cell, int batch)
{
    m_lastError.clear();
    const int row = m_doc.library().add(clip);
    m_clipList->setCurrentRow(row);
    addRecentFile(clip.path);
    if (m_styling->isContentLoad(batch)) {
        m_messageBar->hide();
        m_styling->contentLoaded(row);
        return;
    }
    if (cell < 0)
        cell = cellForOpenedClip();
    const QString name = QFileInfo(clip.path).fileName();
    if (cell < 0) {
        statusBar()->showMessage(tr("Loaded %1 into the library: every viewport shows a result (%2)")
                                     .arg(name, session::clipSummary(*clip.clip, clip.unitName)));
    } else {
        m_doc.library().show(row, cell);
        statusBar()->showMessage(tr("Loaded %1 into viewport %2 (%3)")
                                     .arg(name)
                                     .arg(cell + 1)
                                     .arg(session::clipSummary(*clip.clip, clip.unitName)));
    }
    // A success after the batch that failed: the newest action worked, the banner goes. Within the
    // failing batch it stays.
    if (m_messageBar->isVisible() && m_messageBar->kind() == MessageBar::Kind::Error && m_errorBatch != batch)
        m_messageBar->hide();
    if (m_messageBar->isVisible() && m_errorBatch == batch)
        statusBar()->showMessage(m_messageBar->text());
}

void MainWindow::onLoadFailed(const QString& path, const QString& message, int batch)
{
    m_lastError = message;
    if (m_styling->isContentLoad(batch))
        m_styling->contentFailed();
    const QString text = tr("Could not open %1: %2").arg(QFileInfo(path).fileName(), message);
    statusBar()->showMessage(text);
    if (m_errorBatch != batch || !m_messageBar->isVisible()) {
        m_errorBatch = batch;
        m_messageBar->showMessage(text, MessageBar::Kind::Error);
    }
}

// File > Open and the recent files: the active viewport, unless it shows the content or a result
// (a clip loaded there would stand among the results under a second title); then the first viewport
// that shows none, else one more viewport; -1 when all twelve show the content and its results.
int MainWindow::cellForOpenedClip()
{
    const int active = m_view->activeCell();
    if (!m_styling->showsStyling(active))
        return active;
    const int grid = m_doc.options().gridSize();
    for (int c = 0; c < grid; ++c)
        if (!m_styling->showsStyling(c))
            return c;
    if (grid >= session::ClipLibrary::kMaxCells)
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

QStringList MainWindow::recentFiles() const
{
    return QSettings().value(kRecentFilesKey).toStringList();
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

// --- The panels that follow the view -------------------------------------------------------------

// After the view shows the document's clips: the timeline's contact rows, the properties, the status.
void MainWindow::onViewSynced()
{
    std::vector<ContactRow> rows;
    for (int row : m_sync->viewOrder()) {
        const session::LibraryClip& clip = m_doc.library().at(row);
        rows.push_back({ render::clipColour(clip.colourIndex), clip.clip->frameTime, clip.analysis->leftContact(),
            clip.analysis->rightContact() });
    }
    m_timeline->setContacts(std::move(rows));
    showProperties();
    showActiveCell();
}

// The view follows the options through m_sync; here the menus and the status follow them.
void MainWindow::applyOptions()
{
    const session::ViewOptions& o = m_doc.options();
    if (o.gridSize() != m_shownGrid) {
        m_shownGrid = o.gridSize();
        if (const int hidden = m_doc.hiddenShowings(); hidden > 0)
            statusBar()->showMessage(tr(
                "%n clip(s) in viewports beyond the grid are kept; grow the grid to see them again", nullptr, hidden));
    }
    for (const auto& [action, get] : m_optionActions) {
        const QSignalBlocker block(action);
        action->setChecked((o.*get)());
    }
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
    const session::LibraryClip& c = m_doc.library().at(row);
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

// --- Drops, keys, window events ------------------------------------------------------------------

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
                m_styling->showResultMenu(m_view->cellAt(e->position().toPoint()), e->globalPosition().toPoint());
            break;
        }
        case QEvent::ContextMenu: {
            auto* e = static_cast<QContextMenuEvent*>(event);
            if (e->reason() == QContextMenuEvent::Keyboard)
                m_styling->showResultMenu(m_view->activeCell(), m_view->mapToGlobal(m_view->rect().center()));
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
    m_styling->preloadLabels(); // the style labels, off the GUI thread
    if (m_offerRestore) {
        m_offerRestore = false; // once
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

// --- Settings ------------------------------------------------------------------------------------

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
    session::ViewOptions& o = m_doc.options();
    o.setGridSize(s.value(kGridKey, 1).toInt());
    o.setTrajectoryVisible(s.value(kTrajectoryKey, true).toBool());
    o.setContactsVisible(s.value(kContactsKey, true).toBool());
    o.setHalfResolutionWhilePlaying(s.value(kFastKey, false).toBool());
    m_doc.clock().setLoop(s.value(kLoopKey, true).toBool());
}

void MainWindow::saveSettings() const
{
    QSettings s;
    const session::ViewOptions& o = m_doc.options();
    s.setValue(kGeometryKey, saveGeometry());
    s.setValue(kStateKey, saveState());
    s.setValue(kGridKey, o.gridSize());
    s.setValue(kTrajectoryKey, o.trajectoryVisible());
    s.setValue(kContactsKey, o.contactsVisible());
    s.setValue(kFastKey, o.halfResolutionWhilePlaying());
    s.setValue(kLoopKey, m_doc.clock().loop());
}

} // namespace ms::widgets
