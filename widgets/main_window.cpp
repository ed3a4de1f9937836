#include "widgets/main_window.h"

#include "io/kinematics.h"
#include "render/palette.h"
#include "render/scene_view.h"
#include "widgets/clip_loader.h"
#include "widgets/message_bar.h"

#include <QAction>
#include <QApplication>
#include <QDockWidget>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QFileDialog>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QKeySequence>
#include <QLabel>
#include <QListWidget>
#include <QMenu>
#include <QMenuBar>
#include <QMimeData>
#include <QPixmap>
#include <QSettings>
#include <QSlider>
#include <QStatusBar>
#include <QUrl>
#include <QVBoxLayout>

namespace ms::widgets {

namespace {

const QString kRecentFilesKey = QStringLiteral("recentFiles");
const QString kLastDirKey = QStringLiteral("lastOpenDir");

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

} // namespace

MainWindow::MainWindow(QWidget* parent) : QMainWindow(parent)
{
    setWindowTitle(tr("MotionStyle Studio"));
    setAcceptDrops(true);
    resize(1280, 800);

    // Centre: message bar, viewport, frame slider.
    auto* centre = new QWidget(this);
    auto* layout = new QVBoxLayout(centre);
    layout->setContentsMargins(0, 0, 0, 0);
    layout->setSpacing(0);
    m_messageBar = new MessageBar(centre);
    m_view = new render::SceneView(centre);
    m_view->setObjectName(QStringLiteral("sceneView"));
    auto* bottom = new QWidget(centre);
    auto* bottomLayout = new QHBoxLayout(bottom);
    bottomLayout->setContentsMargins(8, 4, 8, 4);
    m_frameSlider = new QSlider(Qt::Horizontal, bottom);
    m_frameSlider->setObjectName(QStringLiteral("frameSlider"));
    m_frameSlider->setRange(0, 0);
    m_frameSlider->setEnabled(false);
    m_frameLabel = new QLabel(bottom);
    m_frameLabel->setObjectName(QStringLiteral("frameLabel"));
    m_frameLabel->setMinimumWidth(fontMetrics().horizontalAdvance(QStringLiteral("Frame 00000 / 00000  0000.000 s")));
    bottomLayout->addWidget(m_frameSlider, 1);
    bottomLayout->addWidget(m_frameLabel);
    layout->addWidget(m_messageBar);
    layout->addWidget(m_view, 1);
    layout->addWidget(bottom);
    setCentralWidget(centre);

    connect(m_frameSlider, &QSlider::valueChanged, m_view, &render::SceneView::setFrame);
    connect(m_view, &render::SceneView::frameChanged, this, &MainWindow::onFrameChanged);

    // Clip list.
    auto* dock = new QDockWidget(tr("Clips"), this);
    dock->setObjectName(QStringLiteral("clipDock"));
    m_clipList = new QListWidget(dock);
    m_clipList->setObjectName(QStringLiteral("clipList"));
    dock->setWidget(m_clipList);
    addDockWidget(Qt::LeftDockWidgetArea, dock);
    resizeDocks({dock}, {200}, Qt::Horizontal);

    // Menus.
    QMenu* file = menuBar()->addMenu(tr("&File"));
    QAction* open = file->addAction(tr("&Open..."), this, &MainWindow::onOpenTriggered);
    open->setShortcut(QKeySequence::Open);
    m_recentMenu = file->addMenu(tr("Open &Recent"));
    file->addSeparator();
    QAction* quit = file->addAction(tr("&Quit"), this, &QWidget::close);
    quit->setShortcut(QKeySequence::Quit);
    QMenu* view = menuBar()->addMenu(tr("&View"));
    QAction* frameAll = view->addAction(tr("&Frame All"), m_view, &render::SceneView::frameAll);
    frameAll->setShortcuts({QKeySequence(Qt::Key_F), QKeySequence(Qt::Key_Home)});
    view->addAction(dock->toggleViewAction());
    rebuildRecentMenu();

    statusBar()->showMessage(tr("Open or drop a BVH, FBX or glTF clip."));
    onFrameChanged(0);
}

MainWindow::~MainWindow() = default;

bool MainWindow::openFile(const QString& path)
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
    const int index = int(m_clips.size());
    const QColor colour = render::clipColour(index);
    m_clips.push_back({path, *loaded});
    m_view->addClip(*loaded, colour);

    const QString summary = clipSummary(**loaded, unitName(m_view->clipScale(index)));
    auto* item = new QListWidgetItem(swatch(colour), name, m_clipList);
    item->setToolTip(QStringLiteral("%1\n%2").arg(QFileInfo(path).absoluteFilePath(), summary));
    for (const std::string& w : (*loaded)->warnings)
        item->setToolTip(item->toolTip() + QStringLiteral("\n") + tr("warning: %1").arg(QString::fromStdString(w)));
    statusBar()->showMessage(tr("Loaded %1 (%2)").arg(name, summary));
    if (m_messageBar->kind() == MessageBar::Kind::Error)
        m_messageBar->hide(); // the newest action succeeded

    updateFrameRange();
    addRecentFile(path);
    emit clipLoaded(path);
    return true;
}

int MainWindow::openFiles(const QStringList& paths)
{
    int loaded = 0;
    QString firstError;
    for (const QString& path : paths) {
        if (openFile(path))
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

QStringList MainWindow::clipPaths() const
{
    QStringList out;
    for (const LoadedClip& c : m_clips)
        out << c.path;
    return out;
}

void MainWindow::setFrame(int frame) { m_frameSlider->setValue(frame); }

int MainWindow::frame() const { return m_view->frame(); }

QStringList MainWindow::recentFiles() const { return QSettings().value(kRecentFilesKey).toStringList(); }

void MainWindow::dragEnterEvent(QDragEnterEvent* event)
{
    if (!localFiles(event->mimeData()).isEmpty())
        event->acceptProposedAction();
}

void MainWindow::dragMoveEvent(QDragMoveEvent* event)
{
    if (!localFiles(event->mimeData()).isEmpty())
        event->acceptProposedAction();
}

void MainWindow::dropEvent(QDropEvent* event)
{
    const QStringList files = localFiles(event->mimeData());
    if (files.isEmpty())
        return;
    event->acceptProposedAction();
    openFiles(files);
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

void MainWindow::onFrameChanged(int frame)
{
    if (m_frameSlider->value() != frame) {
        const QSignalBlocker block(m_frameSlider);
        m_frameSlider->setValue(frame);
    }
    const int frames = m_view->frameCount();
    // Times follow the first clip's frame rate (each clip shows the same frame index for now).
    const double frameTime = m_clips.empty() ? 0.0 : m_clips.front().clip->frameTime;
    m_frameLabel->setText(frames == 0 ? tr("No clip")
                                      : tr("Frame %1 / %2  %3 s")
                                            .arg(frame)
                                            .arg(frames - 1)
                                            .arg(frame * frameTime, 0, 'f', 3));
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

void MainWindow::updateFrameRange()
{
    const int frames = m_view->frameCount();
    m_frameSlider->setEnabled(frames > 1);
    m_frameSlider->setRange(0, std::max(0, frames - 1));
    onFrameChanged(m_view->frame());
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
