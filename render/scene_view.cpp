#include "render/scene_view.h"

#include "render/palette.h"
#include "render/vtk/scene.h"
#include "render/vtk/vtkMsOutputWindow.h"
#include "render/vtk/vtkMsTurntableStyle.h"

#include <QKeyEvent>
#include <QMouseEvent>
#include <QOpenGLContext>
#include <QOpenGLExtraFunctions>
#include <QPainter>
#include <QSurfaceFormat>
#include <QWheelEvent>

#include <vtkCamera.h>
#include <vtkCommand.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkGenericRenderWindowInteractor.h>
#include <vtkNew.h>
#include <vtkOpenGLFramebufferObject.h>
#include <vtkOpenGLState.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>

#include <algorithm>
#include <cmath>

namespace ms::render {

namespace {

// Columns x rows for 1..9 cells.
QSize shapeFor(int cells)
{
    static constexpr int kCols[10] = {1, 1, 2, 3, 2, 3, 3, 3, 3, 3};
    const int cols = kCols[std::clamp(cells, 1, 9)];
    return QSize(cols, (cells + cols - 1) / cols);
}

constexpr int kCellGap = 2;                        // pixels between cells
constexpr double kGapColour[3] = {0.30, 0.31, 0.33};
constexpr double kActiveColour[3] = {0.20, 0.52, 0.95};

} // namespace

struct SceneView::Impl {
    explicit Impl(SceneView* view) : q(view) {}

    void onVtkEvent(vtkObject*, unsigned long event, void* data);
    double cellAspect(int cell) const
    {
        const QRect r = cellRect(cell);
        return r.height() > 0 ? double(r.width()) / r.height() : 16.0 / 9.0;
    }
    void frameAll()
    {
        if (linked) {
            Eigen::AlignedBox3d box;
            for (auto& c : cells)
                box.extend(c->bounds());
            cells.front()->frameBox(cellAspect(0), box, cells.front()->leftAxis());
        } else {
            for (int i = 0; i < int(cells.size()); ++i)
                cells[std::size_t(i)]->frameAll(cellAspect(i));
        }
        cameraAuto = true;
    }
    // Cell rectangle in widget (logical) pixels, top-left origin.
    QRect cellRect(int cell) const
    {
        const QSize shape = shapeFor(int(cells.size()));
        const int w = q->width(), h = q->height();
        const int col = cell % shape.width(), row = cell / shape.width();
        const int x0 = col * w / shape.width(), x1 = (col + 1) * w / shape.width();
        const int y0 = row * h / shape.height(), y1 = (row + 1) * h / shape.height();
        const int g = cells.size() > 1 ? kCellGap / 2 : 0;
        return QRect(QPoint(x0 + (col > 0 ? g : 0), y0 + (row > 0 ? g : 0)),
                     QPoint(x1 - 1 - (col + 1 < shape.width() ? g : 0), y1 - 1 - (row + 1 < shape.height() ? g : 0)));
    }
    // Clip names in each cell's top-left corner, in the clips' colours (QPainter on the widget's FBO).
    void paintLabels()
    {
        if (!showLabels)
            return;
        QPainter p(q);
        p.setRenderHint(QPainter::TextAntialiasing);
        QFont font = q->font();
        font.setBold(true);
        p.setFont(font);
        const int line = QFontMetrics(font).height();
        for (int c = 0; c < int(cells.size()); ++c) {
            const QRect r = cellRect(c);
            const Scene& s = *cells[std::size_t(c)];
            for (int i = 0; i < s.clipCount(); ++i) {
                const std::filesystem::path& src = s.clip(i).geometry().clip().sourcePath;
                const QString name = src.empty() ? QStringLiteral("clip %1").arg(i + 1)
                                                 : QString::fromStdString(src.filename().string());
                p.setPen(s.clip(i).colour().darker(130));
                p.drawText(QRect(r.left() + 8, r.top() + 6 + i * line, r.width() - 16, line),
                           Qt::AlignLeft | Qt::AlignVCenter, name);
            }
        }
    }
    // VTK viewports (normalised, bottom-left origin) from the cell rectangles.
    void layoutCells()
    {
        const double w = std::max(1, q->width()), h = std::max(1, q->height());
        for (int i = 0; i < int(cells.size()); ++i) {
            const QRect r = cellRect(i);
            cells[std::size_t(i)]->renderer()->SetViewport(r.left() / w, 1.0 - (r.bottom() + 1) / h,
                                                           (r.right() + 1) / w, 1.0 - r.top() / h);
        }
    }
    // The gaps between cells and a frame around the active cell, drawn into Qt's framebuffer after
    // VTK's image was blitted (scissored clears: no geometry, next to no cost).
    void paintCellFrames(QOpenGLExtraFunctions* f, int dw, int dh) const
    {
        if (cells.size() < 2)
            return;
        const qreal dpr = q->devicePixelRatioF();
        auto fill = [&](const QRect& logical, const double rgb[3]) {
            const QRect r(QPoint(qRound(logical.left() * dpr), qRound(logical.top() * dpr)),
                          QPoint(qRound((logical.right() + 1) * dpr) - 1, qRound((logical.bottom() + 1) * dpr) - 1));
            f->glScissor(r.left(), dh - 1 - r.bottom(), r.width(), r.height());
            f->glClearColor(float(rgb[0]), float(rgb[1]), float(rgb[2]), 1.0f);
            f->glClear(GL_COLOR_BUFFER_BIT);
        };
        (void)dw;
        f->glEnable(GL_SCISSOR_TEST);
        const QSize shape = shapeFor(int(cells.size()));
        const int w = q->width(), h = q->height();
        for (int c = 1; c < shape.width(); ++c) {
            const int x = c * w / shape.width();
            fill(QRect(x - kCellGap / 2, 0, kCellGap, h), kGapColour);
        }
        for (int r = 1; r < shape.height(); ++r) {
            const int y = r * h / shape.height();
            fill(QRect(0, y - kCellGap / 2, w, kCellGap), kGapColour);
        }
        // Unused cells of the last row stay empty (gap colour).
        for (int i = int(cells.size()); i < shape.width() * shape.height(); ++i)
            fill(cellRect(i), kGapColour);
        if (!showActiveFrame)
            return f->glDisable(GL_SCISSOR_TEST);
        const QRect a = cellRect(active);
        constexpr int t = 2; // frame thickness inside the active cell
        fill(QRect(a.left(), a.top(), a.width(), t), kActiveColour);
        fill(QRect(a.left(), a.bottom() - t + 1, a.width(), t), kActiveColour);
        fill(QRect(a.left(), a.top(), t, a.height()), kActiveColour);
        fill(QRect(a.right() - t + 1, a.top(), t, a.height()), kActiveColour);
        f->glDisable(GL_SCISSOR_TEST);
    }
    void addCell()
    {
        cells.push_back(std::make_unique<Scene>());
        Scene& s = *cells.back();
        s.setInPlace(inPlace);
        s.setTrajectoryVisible(showTrajectory);
        s.setContactsVisible(showContacts);
        s.setTime(time);
        s.renderer()->SetUseFXAA(fxaa && !playing);
        if (linked && cells.size() > 1)
            s.renderer()->SetActiveCamera(cells.front()->renderer()->GetActiveCamera());
        s.setFollowRoot(follow, !linked || cells.size() == 1);
        window->AddRenderer(s.renderer());
    }
    // (cell, index in cell) of a global clip index; cell -1 when out of range.
    std::pair<int, int> locate(int index) const
    {
        if (index < 0)
            return {-1, -1};
        for (int c = 0; c < int(cells.size()); ++c) {
            const int n = cells[std::size_t(c)]->clipCount();
            if (index < n)
                return {c, index};
            index -= n;
        }
        return {-1, -1};
    }
    int globalIndex(int cell, int local) const
    {
        int base = 0;
        for (int c = 0; c < cell; ++c)
            base += cells[std::size_t(c)]->clipCount();
        return base + local;
    }
    double frameTime() const
    {
        double ft = 0.0;
        for (auto& c : cells) {
            const double f = c->minFrameTime();
            if (f > 0 && (ft == 0.0 || f < ft))
                ft = f;
        }
        return ft > 0 ? ft : 1.0 / 30.0;
    }
    // VTK renders at this fraction of the widget's pixels (the blit scales it up): 1, or
    // kPlaybackScale while playing (Blender's resolution divider during playback, for llvmpipe).
    double renderScale() const { return playing && playbackScale < 1.0 ? playbackScale : 1.0; }
    int frameOf(double t) const { return int(std::floor(t / frameTime() + 0.5)); }
    // Forwards a mouse event to the interactor in device pixels with Y flipped (VTK's origin is bottom-left).
    void setEventPosition(const QPointF& pos, Qt::KeyboardModifiers mods, bool doubleClick = false)
    {
        const QPointF p = pos * (q->devicePixelRatioF() * renderScale());
        interactor->SetEventInformationFlipY(qRound(p.x()), qRound(p.y()), (mods & Qt::ControlModifier) ? 1 : 0,
                                             (mods & Qt::ShiftModifier) ? 1 : 0, 0, doubleClick ? 1 : 0);
    }

    SceneView* q;
    std::vector<std::unique_ptr<Scene>> cells;
    vtkSmartPointer<vtkGenericOpenGLRenderWindow> window = vtkSmartPointer<vtkGenericOpenGLRenderWindow>::New();
    vtkSmartPointer<vtkGenericRenderWindowInteractor> interactor =
        vtkSmartPointer<vtkGenericRenderWindowInteractor>::New();
    QMetaObject::Connection contextConnection;
    bool inPaint = false;
    bool cameraAuto = true; // the camera was placed by frameAll() and not moved by the user since
    int active = 0;
    bool linked = false;
    bool inPlace = false;
    bool follow = false;
    bool showTrajectory = true;
    bool showContacts = true;
    bool fxaa = true;
    bool playing = false;
    double playbackScale = 1.0;
    bool showLabels = true;
    bool showActiveFrame = true;
    double time = 0.0;
    int lastFrame = 0;
    // The VTK button a Qt press was mapped to (so its release matches).
    unsigned long pressedVtkButton = 0;
};

void SceneView::Impl::onVtkEvent(vtkObject*, unsigned long event, void* data)
{
    switch (event) {
    case vtkCommand::WindowMakeCurrentEvent:
        // Only when needed: re-binding Qt's FBO on each of VTK's MakeCurrent calls breaks VTK's own
        // framebuffers (reference-engineering.md pitfall 4).
        if (QOpenGLContext::currentContext() != q->context()) {
            q->makeCurrent();
            window->GetState()->ResetFramebufferBindings();
        }
        break;
    case vtkCommand::WindowIsCurrentEvent:
        *static_cast<bool*>(data) = q->context() && QOpenGLContext::currentContext() == q->context();
        break;
    case vtkCommand::WindowFrameEvent:
        if (!inPaint)
            q->update(); // VTK rendered outside paintGL: show it
        break;
    case vtkCommand::RenderEvent:
        q->update(); // the interactor wants a frame
        break;
    default:
        break;
    }
}

SceneView::SceneView(QWidget* parent) : QOpenGLWidget(parent), m_impl(std::make_unique<Impl>(this))
{
    vtkMsOutputWindow::Install();
    setFormat(surfaceFormat());
    setFocusPolicy(Qt::StrongFocus);
    setMinimumSize(160, 120);

    vtkGenericOpenGLRenderWindow* w = m_impl->window;
    m_impl->addCell();
    w->SetReadyForRendering(false); // no GL context until initializeGL
    w->SetFrameBlitModeToNoBlit();  // paintGL blits into Qt's FBO itself
    w->SetMultiSamples(0);          // MSAA costs ~3x on llvmpipe; FXAA smooths instead
    for (unsigned long ev : {vtkCommand::WindowMakeCurrentEvent, vtkCommand::WindowIsCurrentEvent,
                             vtkCommand::WindowFrameEvent})
        w->AddObserver(ev, m_impl.get(), &Impl::onVtkEvent);

    vtkGenericRenderWindowInteractor* i = m_impl->interactor;
    i->SetRenderWindow(w);
    vtkNew<vtkMsTurntableStyle> style;
    i->SetInteractorStyle(style);
    i->EnableRenderOff(); // the style's Render() only fires RenderEvent, which schedules update()
    i->AddObserver(vtkCommand::RenderEvent, m_impl.get(), &Impl::onVtkEvent);
    i->Initialize();

    setAntiAliasing(true);
}

SceneView::~SceneView()
{
    // Disconnect first: ~QOpenGLWidget destroys the context after this destructor (pitfall 17).
    QObject::disconnect(m_impl->contextConnection);
    if (context()) {
        makeCurrent();
        m_impl->window->Finalize();
        doneCurrent();
    }
}

QSurfaceFormat SceneView::surfaceFormat()
{
    QSurfaceFormat fmt;
    fmt.setRenderableType(QSurfaceFormat::OpenGL);
    fmt.setVersion(3, 2);
    fmt.setProfile(QSurfaceFormat::CoreProfile);
    fmt.setRedBufferSize(8);
    fmt.setGreenBufferSize(8);
    fmt.setBlueBufferSize(8);
    fmt.setAlphaBufferSize(8);
    fmt.setDepthBufferSize(24);
    fmt.setStencilBufferSize(0);
    fmt.setSamples(0);
    return fmt;
}

void SceneView::setGridSize(int cells)
{
    cells = std::clamp(cells, 1, kMaxCells);
    const int before = gridSize();
    if (cells == before)
        return;
    if (context())
        makeCurrent(); // renderers going away release GL resources
    while (int(m_impl->cells.size()) > cells) {
        m_impl->window->RemoveRenderer(m_impl->cells.back()->renderer());
        m_impl->cells.back()->renderer()->ReleaseGraphicsResources(m_impl->window);
        m_impl->cells.pop_back();
    }
    while (int(m_impl->cells.size()) < cells)
        m_impl->addCell();
    if (m_impl->active >= cells)
        setActiveCell(cells - 1);
    m_impl->layoutCells();
    // New cells start with the framing their aspect needs; existing ones keep a user's camera.
    if (m_impl->cameraAuto)
        m_impl->frameAll();
    else
        for (int i = before; i < cells; ++i)
            m_impl->cells[std::size_t(i)]->frameAll(m_impl->cellAspect(i));
    update();
    emit gridSizeChanged(cells);
    if (cells < before)
        emit clipsChanged();
}

int SceneView::gridSize() const { return int(m_impl->cells.size()); }

QSize SceneView::gridShape() const { return shapeFor(gridSize()); }

int SceneView::cellAt(const QPoint& pos) const
{
    for (int i = 0; i < gridSize(); ++i)
        if (m_impl->cellRect(i).contains(pos))
            return i;
    return -1;
}

QRect SceneView::cellRect(int cell) const
{
    if (cell < 0 || cell >= gridSize())
        return {};
    return m_impl->cellRect(cell);
}

void SceneView::setActiveCell(int cell)
{
    cell = std::clamp(cell, 0, gridSize() - 1);
    if (cell == m_impl->active)
        return;
    m_impl->active = cell;
    m_impl->layoutCells();
    update();
    emit activeCellChanged(cell);
}

int SceneView::activeCell() const { return m_impl->active; }

int SceneView::cellClipCount(int cell) const
{
    return cell >= 0 && cell < gridSize() ? m_impl->cells[std::size_t(cell)]->clipCount() : 0;
}

int SceneView::clipCell(int index) const { return m_impl->locate(index).first; }

void SceneView::setLinkedCameras(bool linked)
{
    if (linked == m_impl->linked)
        return;
    m_impl->linked = linked;
    vtkCamera* shared = m_impl->cells.front()->renderer()->GetActiveCamera();
    for (std::size_t i = 1; i < m_impl->cells.size(); ++i) {
        vtkRenderer* r = m_impl->cells[i]->renderer();
        if (linked) {
            r->SetActiveCamera(shared);
        } else {
            vtkNew<vtkCamera> own;
            own->DeepCopy(shared);
            r->SetActiveCamera(own);
        }
    }
    for (std::size_t i = 0; i < m_impl->cells.size(); ++i)
        m_impl->cells[i]->setFollowRoot(m_impl->follow, !linked || i == 0);
    if (linked)
        m_impl->frameAll();
    update();
}

bool SceneView::linkedCameras() const { return m_impl->linked; }

int SceneView::addClip(std::shared_ptr<const io::Clip> clip, const QColor& colour)
{
    return addClipToCell(m_impl->active, std::move(clip), colour);
}

int SceneView::addClipToCell(int cell, std::shared_ptr<const io::Clip> clip, const QColor& colour)
{
    cell = std::clamp(cell, 0, gridSize() - 1);
    Scene& scene = *m_impl->cells[std::size_t(cell)];
    const bool first = scene.clipCount() == 0;
    const int local = scene.addClip(std::move(clip), colour);
    scene.setTime(m_impl->time);
    if (first) {
        if (m_impl->linked) {
            if (m_impl->cameraAuto)
                m_impl->frameAll();
        } else {
            scene.frameAll(m_impl->cellAspect(cell));
        }
    }
    update();
    emit clipsChanged();
    return m_impl->globalIndex(cell, local);
}

int SceneView::addClip(const io::Clip& clip, const QColor& colour)
{
    return addClip(std::make_shared<const io::Clip>(clip), colour);
}

void SceneView::setClips(const std::vector<std::shared_ptr<const io::Clip>>& clips)
{
    for (auto& c : m_impl->cells)
        c->clearClips();
    Scene& scene = *m_impl->cells[std::size_t(m_impl->active)];
    for (std::size_t i = 0; i < clips.size(); ++i)
        scene.addClip(clips[i], clipColour(int(i)));
    scene.setTime(m_impl->time);
    if (m_impl->cameraAuto)
        m_impl->frameAll();
    update();
    emit clipsChanged();
}

void SceneView::removeClip(int index)
{
    const auto [cell, local] = m_impl->locate(index);
    if (cell < 0)
        return;
    m_impl->cells[std::size_t(cell)]->removeClip(local);
    update();
    emit clipsChanged();
}

void SceneView::clearClips()
{
    for (auto& c : m_impl->cells)
        c->clearClips();
    update();
    emit clipsChanged();
}

int SceneView::clipCount() const
{
    int n = 0;
    for (auto& c : m_impl->cells)
        n += c->clipCount();
    return n;
}

DisplayScale SceneView::clipScale(int index) const
{
    const auto [cell, local] = m_impl->locate(index);
    if (cell < 0)
        return {};
    return m_impl->cells[std::size_t(cell)]->clip(local).geometry().scale();
}

void SceneView::setClipColour(int index, const QColor& colour)
{
    const auto [cell, local] = m_impl->locate(index);
    if (cell < 0)
        return;
    m_impl->cells[std::size_t(cell)]->clip(local).setColour(colour);
    update();
}

void SceneView::setClipVisible(int index, bool visible)
{
    const auto [cell, local] = m_impl->locate(index);
    if (cell < 0)
        return;
    m_impl->cells[std::size_t(cell)]->clip(local).setVisible(visible);
    update();
}

const io::Clip& SceneView::clip(int index) const
{
    const auto [cell, local] = m_impl->locate(index);
    return m_impl->cells[std::size_t(std::max(cell, 0))]->clip(local).geometry().clip();
}

const ClipAnalysis& SceneView::clipAnalysis(int index) const
{
    const auto [cell, local] = m_impl->locate(index);
    return m_impl->cells[std::size_t(std::max(cell, 0))]->clip(local).analysis();
}

QColor SceneView::clipColourAt(int index) const
{
    const auto [cell, local] = m_impl->locate(index);
    return cell < 0 ? QColor() : m_impl->cells[std::size_t(cell)]->clip(local).colour();
}

int SceneView::clipFrame(int index) const
{
    const auto [cell, local] = m_impl->locate(index);
    return cell < 0 ? -1 : m_impl->cells[std::size_t(cell)]->clip(local).frame();
}

void SceneView::setTime(double seconds)
{
    seconds = std::max(0.0, seconds);
    if (seconds == m_impl->time)
        return;
    m_impl->time = seconds;
    for (auto& c : m_impl->cells)
        c->setTime(seconds);
    update();
    emit timeChanged(seconds);
    const int f = m_impl->frameOf(seconds);
    if (f != m_impl->lastFrame) {
        m_impl->lastFrame = f;
        emit frameChanged(f);
    }
}

double SceneView::time() const { return m_impl->time; }

double SceneView::duration() const
{
    double d = 0.0;
    for (auto& c : m_impl->cells)
        d = std::max(d, c->duration());
    return d;
}

double SceneView::frameTime() const { return m_impl->frameTime(); }

void SceneView::setFrame(int frame) { setTime(std::max(0, frame) * frameTime()); }

int SceneView::frame() const { return m_impl->frameOf(m_impl->time); }

int SceneView::frameCount() const
{
    if (clipCount() == 0)
        return 0;
    return int(std::floor(duration() / frameTime() + 0.5)) + 1;
}

void SceneView::setInPlace(bool on)
{
    m_impl->inPlace = on;
    for (auto& c : m_impl->cells)
        c->setInPlace(on);
    update();
}

bool SceneView::inPlace() const { return m_impl->inPlace; }

void SceneView::setFollowRoot(bool on)
{
    m_impl->follow = on;
    for (std::size_t i = 0; i < m_impl->cells.size(); ++i)
        m_impl->cells[i]->setFollowRoot(on, !m_impl->linked || i == 0);
    update();
}

bool SceneView::followRoot() const { return m_impl->follow; }

void SceneView::setTrajectoryVisible(bool on)
{
    m_impl->showTrajectory = on;
    for (auto& c : m_impl->cells)
        c->setTrajectoryVisible(on);
    update();
}

void SceneView::setContactsVisible(bool on)
{
    m_impl->showContacts = on;
    for (auto& c : m_impl->cells)
        c->setContactsVisible(on);
    update();
}

void SceneView::frameAll()
{
    m_impl->frameAll();
    update();
}

QVector3D SceneView::cameraPosition() const
{
    const double* p = m_impl->cells[std::size_t(m_impl->active)]->renderer()->GetActiveCamera()->GetPosition();
    return QVector3D(float(p[0]), float(p[1]), float(p[2]));
}

QVector3D SceneView::cameraFocalPoint() const
{
    const double* p = m_impl->cells[std::size_t(m_impl->active)]->renderer()->GetActiveCamera()->GetFocalPoint();
    return QVector3D(float(p[0]), float(p[1]), float(p[2]));
}

QImage SceneView::renderImage()
{
    // grabFramebuffer() renders through paintGL (also when never shown) and reads the FBO back.
    return grabFramebuffer().convertToFormat(QImage::Format_RGB32);
}

void SceneView::setLabelsVisible(bool on)
{
    m_impl->showLabels = on;
    update();
}

void SceneView::setActiveCellFrameVisible(bool on)
{
    m_impl->showActiveFrame = on;
    update();
}

void SceneView::setAntiAliasing(bool on)
{
    m_impl->fxaa = on;
    for (auto& c : m_impl->cells)
        c->renderer()->SetUseFXAA(on && !m_impl->playing);
    update();
}

void SceneView::setPlaying(bool playing)
{
    if (playing == m_impl->playing)
        return;
    m_impl->playing = playing;
    setAntiAliasing(m_impl->fxaa);
    update(); // paintGL resizes VTK's window to the new render scale
}

void SceneView::setPlaybackResolution(double scale) { m_impl->playbackScale = std::clamp(scale, 0.25, 1.0); update(); }

double SceneView::playbackResolution() const { return m_impl->playbackScale; }

bool SceneView::isPlaying() const { return m_impl->playing; }

void SceneView::initializeGL()
{
    // Runs again after reparenting into another window (a new context): hook its destruction anew.
    QObject::disconnect(m_impl->contextConnection);
    m_impl->contextConnection = connect(context(), &QOpenGLContext::aboutToBeDestroyed, this, [this] {
        makeCurrent();
        m_impl->window->Finalize();
        doneCurrent();
    });
    m_impl->window->SetOwnContext(false);
    m_impl->window->SetReadyForRendering(true);
    m_impl->window->OpenGLInitContext();
}

void SceneView::resizeGL(int w, int h)
{
    const qreal dpr = devicePixelRatioF();
    const double scale = m_impl->renderScale();
    const int dw = std::max(1, int(std::lround(w * dpr * scale))), dh = std::max(1, int(std::lround(h * dpr * scale)));
    m_impl->interactor->UpdateSize(dw, dh);
    m_impl->window->SetSize(dw, dh);
    m_impl->window->SetDPI(int(std::lround(72 * dpr * scale)));
    m_impl->layoutCells();
    if (m_impl->cameraAuto)
        m_impl->frameAll(); // keep the automatic framing right for the new aspect
}

void SceneView::paintGL()
{
    vtkGenericOpenGLRenderWindow* w = m_impl->window;
    // A widget that was never shown gets no resizeGL(): VTK would render at its default 300x300 and
    // the blit below would stretch that (blurry screenshots). Size it here.
    {
        const double scale = devicePixelRatioF() * m_impl->renderScale();
        const int* size = w->GetSize();
        if (size[0] != std::max(1, int(std::lround(width() * scale))) ||
            size[1] != std::max(1, int(std::lround(height() * scale))))
            resizeGL(width(), height());
    }
    m_impl->inPaint = true;
    w->Render();
    m_impl->inPaint = false;

    makeCurrent(); // rebinds Qt's FBO
    QOpenGLExtraFunctions* f = context()->extraFunctions();
    const qreal dpr = devicePixelRatioF();
    const int dw = qRound(width() * dpr), dh = qRound(height() * dpr);
    f->glBindFramebuffer(GL_DRAW_FRAMEBUFFER, defaultFramebufferObject());
    const GLenum buffer = GL_COLOR_ATTACHMENT0;
    f->glDrawBuffers(1, &buffer);
    const GLboolean scissor = f->glIsEnabled(GL_SCISSOR_TEST);
    if (scissor)
        f->glDisable(GL_SCISSOR_TEST);
    const int* s = w->GetRenderFramebuffer()->GetLastSize();
    w->BlitDisplayFramebuffer(0, 0, 0, s[0], s[1], 0, 0, dw, dh, GL_COLOR_BUFFER_BIT, GL_LINEAR);
    f->glDisable(GL_SCISSOR_TEST);
    m_impl->paintCellFrames(f, dw, dh);
    // No alpha pass here: the renderers' backgrounds have alpha 1 (Scene), so the image is opaque
    // already; a full-window colour-masked clear cost a whole extra pass on llvmpipe.
    if (scissor)
        f->glEnable(GL_SCISSOR_TEST);
    m_impl->paintLabels();
    w->GetState()->ResetFramebufferBindings();
}

namespace {

// Which VTK trackball button a Qt press drives: VTK's left = orbit, middle = pan, right = zoom.
unsigned long vtkPressFor(Qt::MouseButton button, Qt::KeyboardModifiers mods)
{
    const bool shift = mods & Qt::ShiftModifier, ctrl = mods & Qt::ControlModifier, alt = mods & Qt::AltModifier;
    switch (button) {
    case Qt::LeftButton: // VTK and Maya (Alt+left): orbit; Shift+left: pan
        return shift && !alt ? vtkCommand::MiddleButtonPressEvent : vtkCommand::LeftButtonPressEvent;
    case Qt::MiddleButton: // Blender: orbit, Shift = pan, Ctrl = zoom; Maya: Alt+middle = pan
        if (shift || alt)
            return vtkCommand::MiddleButtonPressEvent;
        return ctrl ? vtkCommand::RightButtonPressEvent : vtkCommand::LeftButtonPressEvent;
    case Qt::RightButton: // VTK and Maya (Alt+right): zoom
        return vtkCommand::RightButtonPressEvent;
    default:
        return 0;
    }
}

unsigned long vtkReleaseFor(unsigned long press)
{
    switch (press) {
    case vtkCommand::LeftButtonPressEvent: return vtkCommand::LeftButtonReleaseEvent;
    case vtkCommand::MiddleButtonPressEvent: return vtkCommand::MiddleButtonReleaseEvent;
    case vtkCommand::RightButtonPressEvent: return vtkCommand::RightButtonReleaseEvent;
    default: return 0;
    }
}

} // namespace

void SceneView::mousePressEvent(QMouseEvent* event)
{
    const int cell = cellAt(event->position().toPoint());
    if (cell >= 0)
        setActiveCell(cell);
    const unsigned long press = vtkPressFor(event->button(), event->modifiers());
    if (press == 0 || m_impl->pressedVtkButton != 0) {
        event->accept();
        return;
    }
    m_impl->cameraAuto = false;
    m_impl->pressedVtkButton = press;
    // The bindings are resolved here, so VTK sees no modifiers (its own Shift/Ctrl meanings stay off).
    m_impl->setEventPosition(event->position(), Qt::NoModifier);
    m_impl->interactor->InvokeEvent(press, event);
    event->accept();
}

void SceneView::mouseReleaseEvent(QMouseEvent* event)
{
    m_impl->setEventPosition(event->position(), Qt::NoModifier);
    if (m_impl->pressedVtkButton != 0 && event->buttons() == Qt::NoButton) {
        m_impl->interactor->InvokeEvent(vtkReleaseFor(m_impl->pressedVtkButton), event);
        m_impl->pressedVtkButton = 0;
    }
    event->accept();
}

void SceneView::mouseMoveEvent(QMouseEvent* event)
{
    m_impl->setEventPosition(event->position(), Qt::NoModifier);
    m_impl->interactor->InvokeEvent(vtkCommand::MouseMoveEvent, event);
    event->accept();
}

void SceneView::mouseDoubleClickEvent(QMouseEvent* event)
{
    // Treated as a press, so a quick second click still starts a drag.
    mousePressEvent(event);
}

void SceneView::wheelEvent(QWheelEvent* event)
{
    const int dy = event->angleDelta().y();
    if (dy == 0) {
        event->ignore();
        return;
    }
    m_impl->cameraAuto = false;
    const int cell = cellAt(event->position().toPoint());
    if (cell >= 0)
        setActiveCell(cell);
    m_impl->setEventPosition(event->position(), Qt::NoModifier);
    m_impl->interactor->InvokeEvent(dy > 0 ? vtkCommand::MouseWheelForwardEvent : vtkCommand::MouseWheelBackwardEvent,
                                    event);
    event->accept();
}

void SceneView::keyPressEvent(QKeyEvent* event)
{
    if (event->key() == Qt::Key_F || event->key() == Qt::Key_Home) {
        frameAll();
        event->accept();
        return;
    }
    QOpenGLWidget::keyPressEvent(event);
}

} // namespace ms::render
