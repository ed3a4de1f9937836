#include "widgets/main_window.h"

#include "io/kinematics.h"
#include "render/motion_analysis.h"
#include "render/palette.h"
#include "render/scene_view.h"
#include "widgets/clip_loader.h"
#include "widgets/message_bar.h"
#include "widgets/timeline.h"

#include <QAction>
#include <QActionGroup>
#include <QApplication>
#include <QCloseEvent>
#include <QDockWidget>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QKeyEvent>
#include <QKeySequence>
#include <QLabel>
#include <QListWidget>
#include <QMenu>
#include <QMenuBar>
#include <QMimeData>
#include <QPixmap>
#include <QSettings>
#include <QStatusBar>
#include <QUrl>
#include <QVBoxLayout>

namespace ms::widgets {

// The clip library: each loaded file once; rows drag onto viewports (as the row number, plus the
// file's URL for other applications).
class ClipLibrary : public QListWidget
{
public:
    explicit ClipLibrary(QWidget* parent) : QListWidget(parent)
    {
        setDragEnabled(true);
        setDragDropMode(QAbstractItemView::DragOnly);
        setDefaultDropAction(Qt::CopyAction); // a drop shows the clip; the library keeps it
        setSelectionMode(QAbstractItemView::SingleSelection);
    }
    std::vector<QString> paths; // per row

protected:
    Qt::DropActions supportedDropActions() const override { return Qt::CopyAction; }
    QStringList mimeTypes() const override { return {QString::fromLatin1(MainWindow::kClipMimeType), QStringLiteral("text/uri-list")}; }
    QMimeData* mimeData(const QList<QListWidgetItem*>& items) const override
    {
        if (items.isEmpty())
            return nullptr;
        auto* mime = new QMimeData;
        const int r = row(items.front());
        mime->setData(QString::fromLatin1(MainWindow::kClipMimeType), QByteArray::number(r));
        if (r >= 0 && std::size_t(r) < paths.size())
            mime->setUrls({QUrl::fromLocalFile(QFileInfo(paths[std::size_t(r)]).absoluteFilePath())});
        return mime;
    }
};

namespace {

const QString kRecentFilesKey = QStringLiteral("recentFiles");
const QString kLastDirKey = QStringLiteral("lastOpenDir");
const QString kGeometryKey = QStringLiteral("window/geometry");
const QString kStateKey = QStringLiteral("window/state");
const QString kGridKey = QStringLiteral("view/grid");
const QString kLinkKey = QStringLiteral("view/linkCameras");
const QString kFollowKey = QStringLiteral("view/followRoot");
const QString kInPlaceKey = QStringLiteral("view/inPlace");
const QString kTrajectoryKey = QStringLiteral("view/trajectory");
const QString kContactsKey = QStringLiteral("view/contacts");
const QString kLoopKey = QStringLiteral("playback/loop");
const QString kSpeedKey = QStringLiteral("playback/speed");
const QString kFastKey = QStringLiteral("playback/halfResolution");

QString unitName(const render::DisplayScale& scale)
{
    if (scale.unit == io::LengthUnit::Unknown)
        return MainWindow::tr("unknown unit (shown %1 m tall)").arg(scale.standingHeight, 0, 'f', 2);
    return QString::fromUtf8(io::toString(scale.unit).data(), int(io::toString(scale.unit).size()));
}

QIcon swatch(const QColor& colour)
{
    QPixmap pixmap(14, 14);
    pixmap.fill(colour);
    return QIcon(pixmap);
}

const char* const kPropertyNames[] = {"Name", "Format", "Joints", "Frames", "Frame rate", "Duration", "Unit", "Viewports", "Path"};

} // namespace

MainWindow::MainWindow(QWidget* parent) : QMainWindow(parent)
{
    setWindowTitle(tr("MotionStyle Studio"));
    setAcceptDrops(true);
    resize(1280, 800);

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
    m_timeline = new Timeline(centre);
    layout->addWidget(m_messageBar);
    layout->addWidget(m_view, 1);
    layout->addWidget(m_timeline);
    setCentralWidget(centre);

    connect(m_timeline, &Timeline::timeChanged, m_view, &render::SceneView::setTime);
    connect(m_timeline, &Timeline::playingChanged, m_view, &render::SceneView::setPlaying);
    connect(m_timeline, &Timeline::inPlaceToggled, m_view, &render::SceneView::setInPlace);
    connect(m_timeline, &Timeline::followRootToggled, m_view, &render::SceneView::setFollowRoot);
    connect(m_timeline, &Timeline::linkedCamerasToggled, m_view, &render::SceneView::setLinkedCameras);
    connect(m_timeline, &Timeline::gridSizeChanged, this, &MainWindow::setGridSize);
    connect(m_view, &render::SceneView::clipsChanged, this, &MainWindow::onClipsChanged);
    connect(m_view, &render::SceneView::activeCellChanged, this, &MainWindow::onActiveCellChanged);
    connect(m_view, &render::SceneView::gridSizeChanged, this, [this](int n) {
        m_timeline->setGridSize(n);
        for (std::size_t i = 0; i < m_gridActions.size(); ++i)
            m_gridActions[i]->setChecked(int(i) + 1 == n);
        onActiveCellChanged(m_view->activeCell());
    });

    // Clip library.
    auto* dock = new QDockWidget(tr("Clip Library"), this);
    dock->setObjectName(QStringLiteral("clipDock"));
    m_clipList = new ClipLibrary(dock);
    m_clipList->setObjectName(QStringLiteral("clipList"));
    m_clipList->setToolTip(tr("Drag a clip onto a viewport to show it there"));
    dock->setWidget(m_clipList);
    addDockWidget(Qt::LeftDockWidgetArea, dock);
    connect(m_clipList, &QListWidget::currentRowChanged, this, &MainWindow::onLibrarySelectionChanged);
    connect(m_clipList, &QListWidget::itemDoubleClicked, this,
            [this](QListWidgetItem* item) { showClipInCell(m_clipList->row(item), m_view->activeCell()); });

    // Clip properties.
    auto* propertiesDock = new QDockWidget(tr("Clip Properties"), this);
    propertiesDock->setObjectName(QStringLiteral("propertiesDock"));
    m_properties = new QWidget(propertiesDock);
    m_properties->setObjectName(QStringLiteral("clipProperties"));
    auto* form = new QFormLayout(m_properties);
    for (const char* name : kPropertyNames) {
        auto* value = new QLabel(QStringLiteral("-"), m_properties);
        value->setObjectName(QStringLiteral("property_") + QString::fromLatin1(name).toLower().replace(QLatin1Char(' '), QLatin1Char('_')));
        value->setTextInteractionFlags(Qt::TextSelectableByMouse);
        value->setWordWrap(true);
        form->addRow(tr(name) + QLatin1Char(':'), value);
        m_propertyValues.push_back(value);
    }
    propertiesDock->setWidget(m_properties);
    addDockWidget(Qt::LeftDockWidgetArea, propertiesDock);
    resizeDocks({dock, propertiesDock}, {220, 220}, Qt::Horizontal);

    // Menus.
    QMenu* file = menuBar()->addMenu(tr("&File"));
    QAction* open = file->addAction(tr("&Open..."), this, &MainWindow::onOpenTriggered);
    open->setShortcut(QKeySequence::Open);
    m_recentMenu = file->addMenu(tr("Open &Recent"));
    file->addAction(tr("&Clear Viewport"), this, [this] {
        const int cell = m_view->activeCell();
        for (int i = m_view->clipCount() - 1; i >= 0; --i)
            if (m_view->clipCell(i) == cell)
                m_view->removeClip(i);
    });
    file->addSeparator();
    QAction* quit = file->addAction(tr("&Quit"), this, &QWidget::close);
    quit->setShortcut(QKeySequence::Quit);

    QMenu* view = menuBar()->addMenu(tr("&View"));
    QAction* frameAll = view->addAction(tr("&Frame All"), m_view, &render::SceneView::frameAll);
    frameAll->setShortcuts({QKeySequence(Qt::Key_F), QKeySequence(Qt::Key_Home)});
    QMenu* grid = view->addMenu(tr("&Grid"));
    auto* gridGroup = new QActionGroup(this);
    for (int n = 1; n <= render::SceneView::kMaxCells; ++n) {
        QAction* a = grid->addAction(tr("%1 viewport(s)").arg(n), this, [this, n] { setGridSize(n); });
        a->setCheckable(true);
        a->setChecked(n == 1);
        a->setShortcut(QKeySequence(Qt::CTRL | Qt::Key(Qt::Key_0 + n)));
        gridGroup->addAction(a);
        m_gridActions.push_back(a);
    }
    auto addToggle = [&](QMenu* menu, const QString& text, bool on, auto slot) {
        QAction* a = menu->addAction(text);
        a->setCheckable(true);
        a->setChecked(on);
        connect(a, &QAction::toggled, this, slot);
        return a;
    };
    QAction* link = addToggle(view, tr("&Link Cameras"), false, [this](bool on) { m_timeline->setLinkedCameras(on); });
    QAction* follow = addToggle(view, tr("F&ollow Root"), false, [this](bool on) { m_timeline->setFollowRoot(on); });
    QAction* inPlace = addToggle(view, tr("&In Place"), false, [this](bool on) { m_timeline->setInPlace(on); });
    connect(m_timeline, &Timeline::linkedCamerasToggled, link, &QAction::setChecked);
    connect(m_timeline, &Timeline::followRootToggled, follow, &QAction::setChecked);
    connect(m_timeline, &Timeline::inPlaceToggled, inPlace, &QAction::setChecked);
    QAction* trajectory = addToggle(view, tr("Root &Trajectory"), true, [this](bool on) { m_view->setTrajectoryVisible(on); });
    trajectory->setObjectName(QStringLiteral("trajectoryAction"));
    QAction* contacts = addToggle(view, tr("Foot &Contacts"), true, [this](bool on) { m_view->setContactsVisible(on); });
    contacts->setObjectName(QStringLiteral("contactsAction"));
    view->addSeparator();
    view->addAction(dock->toggleViewAction());
    view->addAction(propertiesDock->toggleViewAction());

    // Playback: the keys themselves are handled in keyPressEvent (they must work from any viewport).
    QMenu* playback = menuBar()->addMenu(tr("&Playback"));
    playback->addAction(tr("Play / Pause\tSpace"), m_timeline, &Timeline::togglePlay);
    playback->addAction(tr("Next Frame\tRight"), m_timeline, [this] { m_timeline->step(1); });
    playback->addAction(tr("Previous Frame\tLeft"), m_timeline, [this] { m_timeline->step(-1); });
    playback->addAction(tr("10 Frames Forward\tUp"), m_timeline, [this] { m_timeline->step(10); });
    playback->addAction(tr("10 Frames Back\tDown"), m_timeline, [this] { m_timeline->step(-10); });
    playback->addAction(tr("First Frame"), m_timeline, [this] { m_timeline->seek(0.0); });
    QAction* loop = addToggle(playback, tr("&Loop"), true, [this](bool on) { m_timeline->setLoop(on); });
    connect(m_timeline, &Timeline::loopToggled, loop, &QAction::setChecked);
    QAction* fast = addToggle(playback, tr("&Half Resolution While Playing"), true,
                              [this](bool on) { m_view->setPlaybackResolution(on ? 0.5 : 1.0); });
    fast->setObjectName(QStringLiteral("fastPlaybackAction"));
    fast->setToolTip(tr("Render a quarter of the pixels during playback (the paused frame is full resolution)"));
    m_view->setPlaybackResolution(0.5);
    QMenu* speed = playback->addMenu(tr("&Speed"));
    for (double s : {0.25, 0.5, 1.0, 2.0, 4.0})
        speed->addAction(QStringLiteral("%1x").arg(s), m_timeline, [this, s] { m_timeline->setSpeed(s); });
    rebuildRecentMenu();

    m_cellLabel = new QLabel(this);
    statusBar()->addPermanentWidget(m_cellLabel);
    statusBar()->showMessage(tr("Open or drop a BVH, FBX or glTF clip."));
    restoreSettings();
    onActiveCellChanged(m_view->activeCell());
    onClipsChanged();
}

MainWindow::~MainWindow() = default;

bool MainWindow::openFile(const QString& path, int cell)
{
    const QString name = QFileInfo(path).fileName();
    Result<std::shared_ptr<const io::Clip>> loaded = loadClipFile(path);
    if (!loaded) {
        m_lastError = QString::fromStdString(toDisplayString(loaded.error()));
        const QString text = tr("Could not open %1: %2").arg(name, m_lastError);
        statusBar()->showMessage(text);
        m_messageBar->showMessage(text, MessageBar::Kind::Error);
        emit loadFailed(text);
        return false;
    }
    m_lastError.clear();
    const int row = int(m_clips.size());
    const QColor colour = render::clipColour(row);
    m_clips.push_back({path, *loaded, colour, {}});
    if (cell < 0)
        cell = m_view->activeCell();
    const int index = m_view->addClipToCell(cell, *loaded, colour);
    m_clips.back().unitName = unitName(m_view->clipScale(index));

    const QString summary = clipSummary(**loaded, m_clips.back().unitName);
    auto* item = new QListWidgetItem(swatch(colour), name, m_clipList);
    m_clipList->paths.push_back(path);
    item->setToolTip(QStringLiteral("%1\n%2").arg(QFileInfo(path).absoluteFilePath(), summary));
    for (const std::string& w : (*loaded)->warnings)
        item->setToolTip(item->toolTip() + QStringLiteral("\n") + tr("warning: %1").arg(QString::fromStdString(w)));
    m_clipList->setCurrentRow(row);
    statusBar()->showMessage(tr("Loaded %1 into viewport %2 (%3)").arg(name).arg(cell + 1).arg(summary));
    if (m_messageBar->kind() == MessageBar::Kind::Error)
        m_messageBar->hide(); // the newest action succeeded

    addRecentFile(path);
    emit clipLoaded(path);
    return true;
}

int MainWindow::openFiles(const QStringList& paths, bool distribute, int cell)
{
    int loaded = 0;
    QString firstError;
    for (int i = 0; i < paths.size(); ++i) {
        const int target = distribute ? i % m_view->gridSize() : cell;
        if (openFile(paths[i], target))
            ++loaded;
        else if (firstError.isEmpty())
            firstError = m_messageBar->text();
    }
    // Keep a failure visible even when later files of the same batch loaded.
    if (!firstError.isEmpty()) {
        m_messageBar->showMessage(firstError, MessageBar::Kind::Error);
        statusBar()->showMessage(firstError);
    }
    return loaded;
}

bool MainWindow::showClipInCell(int row, int cell)
{
    if (row < 0 || std::size_t(row) >= m_clips.size())
        return false;
    const LoadedClip& c = m_clips[std::size_t(row)];
    m_view->addClipToCell(cell, c.clip, c.colour);
    statusBar()->showMessage(tr("Showing %1 in viewport %2").arg(QFileInfo(c.path).fileName()).arg(cell + 1));
    return true;
}

QStringList MainWindow::clipPaths() const
{
    QStringList out;
    for (const LoadedClip& c : m_clips)
        out << c.path;
    return out;
}

void MainWindow::setFrame(int frame) { m_timeline->seekFrame(frame); }

int MainWindow::frame() const { return m_view->frame(); }

void MainWindow::setGridSize(int cells)
{
    m_view->setGridSize(cells);
    m_timeline->setGridSize(m_view->gridSize());
}

QStringList MainWindow::recentFiles() const { return QSettings().value(kRecentFilesKey).toStringList(); }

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
        default:
            break;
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

void MainWindow::closeEvent(QCloseEvent* event)
{
    saveSettings();
    QMainWindow::closeEvent(event);
}

void MainWindow::onOpenTriggered()
{
    QSettings settings;
    const QStringList files = QFileDialog::getOpenFileNames(
        this, tr("Open Clips"), settings.value(kLastDirKey).toString(),
        tr("Motion clips (*.bvh *.fbx *.gltf *.glb *.dae);;BVH (*.bvh);;All files (*)"));
    if (files.isEmpty())
        return;
    settings.setValue(kLastDirKey, QFileInfo(files.front()).absolutePath());
    openFiles(files);
}

void MainWindow::onClipsChanged()
{
    m_timeline->setRange(m_view->duration(), m_view->frameTime());
    std::vector<ContactRow> rows;
    for (int i = 0; i < m_view->clipCount(); ++i) {
        const render::ClipAnalysis& a = m_view->clipAnalysis(i);
        rows.push_back({m_view->clipColourAt(i), m_view->clip(i).frameTime, a.leftContact, a.rightContact});
    }
    m_timeline->setContacts(std::move(rows));
    onLibrarySelectionChanged();
    onActiveCellChanged(m_view->activeCell());
}

void MainWindow::onLibrarySelectionChanged()
{
    const int row = m_clipList->currentRow();
    if (row < 0 || std::size_t(row) >= m_clips.size()) {
        for (QLabel* l : m_propertyValues)
            l->setText(QStringLiteral("-"));
        return;
    }
    const LoadedClip& c = m_clips[std::size_t(row)];
    const io::Clip& clip = *c.clip;
    QStringList cells;
    for (int i = 0; i < m_view->clipCount(); ++i)
        if (&m_view->clip(i) == &clip)
            cells << QString::number(m_view->clipCell(i) + 1);
    const QString values[] = {
        QFileInfo(c.path).fileName(),
        QString::fromStdString(clip.sourceFormat.empty() ? QFileInfo(c.path).suffix().toUpper().toStdString() : clip.sourceFormat),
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

void MainWindow::onActiveCellChanged(int cell)
{
    m_cellLabel->setText(tr("Viewport %1 of %2 (%3 clips)")
                             .arg(cell + 1)
                             .arg(m_view->gridSize())
                             .arg(m_view->cellClipCount(cell)));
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

void MainWindow::restoreSettings()
{
    QSettings s;
    if (s.contains(kGeometryKey))
        restoreGeometry(s.value(kGeometryKey).toByteArray());
    if (s.contains(kStateKey))
        restoreState(s.value(kStateKey).toByteArray());
    setGridSize(s.value(kGridKey, 1).toInt());
    m_timeline->setLinkedCameras(s.value(kLinkKey, false).toBool());
    m_timeline->setFollowRoot(s.value(kFollowKey, false).toBool());
    m_timeline->setInPlace(s.value(kInPlaceKey, false).toBool());
    m_timeline->setLoop(s.value(kLoopKey, true).toBool());
    m_timeline->setSpeed(s.value(kSpeedKey, 1.0).toDouble());
    if (auto* a = findChild<QAction*>(QStringLiteral("trajectoryAction")))
        a->setChecked(s.value(kTrajectoryKey, true).toBool());
    if (auto* a = findChild<QAction*>(QStringLiteral("contactsAction")))
        a->setChecked(s.value(kContactsKey, true).toBool());
    if (auto* a = findChild<QAction*>(QStringLiteral("fastPlaybackAction")))
        a->setChecked(s.value(kFastKey, true).toBool());
}

void MainWindow::saveSettings() const
{
    QSettings s;
    s.setValue(kGeometryKey, saveGeometry());
    s.setValue(kStateKey, saveState());
    s.setValue(kGridKey, m_view->gridSize());
    s.setValue(kLinkKey, m_timeline->linkedCameras());
    s.setValue(kFollowKey, m_timeline->followRoot());
    s.setValue(kInPlaceKey, m_timeline->inPlace());
    s.setValue(kLoopKey, m_timeline->loop());
    s.setValue(kSpeedKey, m_timeline->speed());
    if (auto* a = findChild<QAction*>(QStringLiteral("trajectoryAction")))
        s.setValue(kTrajectoryKey, a->isChecked());
    if (auto* a = findChild<QAction*>(QStringLiteral("contactsAction")))
        s.setValue(kContactsKey, a->isChecked());
    if (auto* a = findChild<QAction*>(QStringLiteral("fastPlaybackAction")))
        s.setValue(kFastKey, a->isChecked());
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
