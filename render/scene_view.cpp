#include "render/scene_view.h"

#include "render/grid_layout.h"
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
#include <vtkMatrix4x4.h>
#include <vtkNew.h>
#include <vtkOpenGLFramebufferObject.h>
#include <vtkOpenGLState.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>

#include <algorithm>
#include <cmath>

namespace ms::render {

namespace {

constexpr double kGapColour[3] = { 0.30, 0.31, 0.33 };
constexpr double kActiveColour[3] = { 0.20, 0.52, 0.95 };

} // namespace

namespace {

// A clip's title in `width` pixels: the name shortened in its middle (its end names the style and
// seed, which tell results apart), then the frame counter, which goes first when even that is short.
QString titleText(
    const QFontMetrics& metrics, const QString& name, const QString& frame, const QString& shortFrame, int width)
{
    // What tells clips apart (the name, its style and seed at the end) goes last: first the frame's
    // count and rate, then the frame number, then the middle of the name.
    const int nameAdvance = metrics.horizontalAdvance(name);
    if (nameAdvance + metrics.horizontalAdvance(frame) <= width)
        return name + frame;
    if (nameAdvance + metrics.horizontalAdvance(shortFrame) <= width)
        return name + shortFrame;
    if (nameAdvance <= width)
        return name;
    // A result's name is "content · style · seed": the content's part is shortened first.
    auto elided = [&](int room) {
        const qsizetype cut = name.indexOf(QStringLiteral(" \u00b7 "));
        if (cut > 0) {
            const QString tail = name.mid(cut);
            const int headRoom = room - metrics.horizontalAdvance(tail);
            if (headRoom >= metrics.horizontalAdvance(QStringLiteral("\u2026")))
                return metrics.elidedText(name.left(cut), Qt::ElideMiddle, headRoom) + tail;
        }
        return metrics.elidedText(name, Qt::ElideMiddle, room);
    };
    const int nameWidth = width - metrics.horizontalAdvance(shortFrame);
    if (nameWidth >= 12 * metrics.averageCharWidth())
        return elided(nameWidth) + shortFrame;
    return elided(width);
}

} // namespace

struct SceneView::Impl {
    explicit Impl(SceneView* view)
        : q(view)
    { }

    void onVtkEvent(vtkObject*, unsigned long event, void* data);
    double cellAspect(int cell) const
    {
        const QRect r = cellRect(cell);
        return r.height() > 0 ? double(r.width()) / r.height() : 16.0 / 9.0;
    }
    // Linked cameras share one vtkCamera, unless they also follow the root: then each cell has its
    // own, moved with its own figure, and syncFollowing() poses them alike.
    bool followLinked() const { return linked && follow; }
    void assignCameras()
    {
        vtkCamera* first = cells.front()->renderer()->GetActiveCamera();
        for (std::size_t i = 1; i < cells.size(); ++i) {
            vtkRenderer* r = cells[i]->renderer();
            const bool shared = r->GetActiveCamera() == first;
            if (linked && !follow && !shared) {
                r->SetActiveCamera(first);
            } else if (!(linked && !follow) && shared) {
                vtkNew<vtkCamera> own;
                own->DeepCopy(first);
                r->SetActiveCamera(own);
            }
        }
        for (auto& c : cells)
            c->setFollowRoot(follow);
    }
    // Linked and following: every cell sees its own figure as the active cell sees its one (the same
    // offset from the figure on the floor, orientation and zoom), so a figure that walks faster or
    // elsewhere stays in its viewport.
    void syncFollowing()
    {
        if (!followLinked() || cells.size() < 2)
            return;
        const Scene& lead = *cells[std::size_t(active)];
        vtkCamera* camera = lead.renderer()->GetActiveCamera();
        Eigen::Vector3d anchor = Eigen::Vector3d::Zero();
        if (!lead.followPoint(anchor))
            return;
        double position[3], focal[3], up[3];
        camera->GetPosition(position);
        camera->GetFocalPoint(focal);
        camera->GetViewUp(up);
        for (int c = 0; c < int(cells.size()); ++c) {
            if (c == active)
                continue;
            Scene& s = *cells[std::size_t(c)];
            Eigen::Vector3d own = anchor;
            s.followPoint(own);
            const double dx = own.x() - anchor.x(), dz = own.z() - anchor.z();
            vtkCamera* other = s.renderer()->GetActiveCamera();
            other->SetFocalPoint(focal[0] + dx, focal[1], focal[2] + dz);
            other->SetPosition(position[0] + dx, position[1], position[2] + dz);
            other->SetViewUp(up);
            other->SetViewAngle(camera->GetViewAngle());
            s.renderer()->ResetCameraClippingRange();
            s.resetFollowAnchor();
        }
    }
    void frameAll()
    {
        if (followLinked()) {
            // Each figure where it is now, all at the scale of the largest.
            Eigen::AlignedBox3d lead = cells[std::size_t(active)]->bounds();
            Eigen::Vector3d half = Eigen::Vector3d::Zero();
            for (auto& c : cells)
                if (!c->bounds().isEmpty())
                    half = half.cwiseMax(0.5 * c->bounds().sizes());
            if (!lead.isEmpty())
                lead = Eigen::AlignedBox3d(lead.center() - half, lead.center() + half);
            cells[std::size_t(active)]->frameBox(cellAspect(active), lead, cells[std::size_t(active)]->leftAxis());
            syncFollowing();
        } else if (linked) {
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
    QRect cellRect(int cell) const { return render::cellRect(q->size(), int(cells.size()), cell); }
    // Per cell: clip names with each clip's own frame in the top-left corner, in the clips' colours;
    // an axis and scale marker in the bottom-left corner; the stamp in the view's bottom-right corner
    // (QPainter on the widget's FBO).
    void paintLabels()
    {
        if (!showLabels)
            return;
        QPainter p(q);
        p.setRenderHint(QPainter::Antialiasing);
        p.setRenderHint(QPainter::TextAntialiasing);
        const QFont font = titleFont();
        p.setFont(font);
        const int line = QFontMetrics(font).height();
        for (int c = 0; c < int(cells.size()); ++c) {
            const QRect r = cellRect(c);
            const Scene& s = *cells[std::size_t(c)];
            for (int i = 0; i < s.clipCount(); ++i) {
                p.setPen(s.clip(i).colour().darker(130));
                p.drawText(QRect(r.left() + 8, r.top() + 6 + i * line, r.width() - 16, line),
                    Qt::AlignLeft | Qt::AlignVCenter, title(c, i));
            }
            paintAxes(p, c);
        }
        if (!stamp.isEmpty()) {
            p.setPen(QColor(40, 40, 45));
            QRect all = q->rect().adjusted(8, 4, -10, -6);
            // Above the corner cell's scale bar (and its "0.5 m") when the two would meet.
            const int corner = q->cellAt(QPoint(q->width() - 1, q->height() - 1));
            if (corner >= 0 && showsAxes(corner)) {
                const double barRight = scaleBarRect(corner).left() + std::max(scaleBarRect(corner).width(), 60.0);
                if (all.right() - QFontMetrics(p.font()).horizontalAdvance(stamp) < barRight + 8)
                    all.setBottom(all.bottom() - 26);
            }
            p.drawText(all, Qt::AlignRight | Qt::AlignBottom, stamp);
        }
    }
    QFont titleFont() const
    {
        QFont font = q->font();
        font.setBold(true);
        return font;
    }
    // Clip `i` of cell `c`'s title as drawn: its name (the source file's) and its own frame.
    QString title(int c, int i) const
    {
        const Scene& s = *cells[std::size_t(c)];
        const io::Clip& clip = s.clip(i).geometry().clip();
        const std::filesystem::path& src = clip.sourcePath;
        const QString name
            = src.empty() ? QStringLiteral("clip %1").arg(i + 1) : QString::fromStdString(src.filename().string());
        const QString frame = QStringLiteral("   %1 / %2 @ %3 fps")
                                  .arg(s.clip(i).frame())
                                  .arg(clip.frameCount - 1)
                                  .arg(clip.fps(), 0, 'g', 4);
        return titleText(QFontMetrics(titleFont()), name, frame, QStringLiteral("   %1").arg(s.clip(i).frame()),
            cellRect(c).width() - 16);
    }
    // Pixels per metre at the focal distance of cell `c`'s camera.
    double pixelsPerMetre(int c) const
    {
        vtkCamera* camera = cells[std::size_t(c)]->renderer()->GetActiveCamera();
        return cellRect(c).height()
            / (2.0 * camera->GetDistance() * std::tan(0.5 * camera->GetViewAngle() * io::kPi / 180.0));
    }
    // The nicest length at least 30 pixels long in every cell (at the scale of the farthest camera).
    double scaleBarMetres() const
    {
        double pxPerMetre = INFINITY;
        for (int c = 0; c < int(cells.size()); ++c)
            pxPerMetre = std::min(pxPerMetre, pixelsPerMetre(c));
        double metres = 1.0;
        for (double m : { 0.1, 0.25, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 50.0 }) {
            metres = m;
            if (m * pxPerMetre >= 30)
                break;
        }
        return metres;
    }
    // Where cell `c`'s floor-scale bar is drawn: from its left end to its right end, on its line.
    QRectF scaleBarRect(int c) const
    {
        const QRect r = cellRect(c);
        const double px = std::min(160.0, scaleBarMetres() * pixelsPerMetre(c));
        return QRectF(QPointF(r.left() + 70, r.bottom() - 16), QSizeF(px, 0));
    }
    // World axes as the cell's camera sees them (X red, Y green, Z blue) and a floor-scale bar sized
    // for the distance of the camera's focal point, labelled in metres.
    // Cells too small for the axes and scale bar show the figures alone.
    bool showsAxes(int c) const
    {
        const QRect r = cellRect(c);
        return r.width() >= 120 && r.height() >= 90;
    }
    void paintAxes(QPainter& p, int c)
    {
        const QRect r = cellRect(c);
        if (!showsAxes(c))
            return;
        vtkCamera* camera = cells[std::size_t(c)]->renderer()->GetActiveCamera();
        vtkMatrix4x4* view = camera->GetViewTransformMatrix();
        const QPointF origin(r.left() + 34, r.bottom() - 34);
        constexpr double kAxisLength = 22.0;
        const QColor colours[3] = { QColor(210, 50, 50), QColor(40, 160, 60), QColor(50, 90, 220) };
        const char* names[3] = { "X", "Y", "Z" };
        QFont small = q->font();
        small.setPointSizeF(small.pointSizeF() * 0.85);
        p.setFont(small);
        for (int a = 0; a < 3; ++a) {
            // The view matrix's rotation maps world axis a to its column a.
            const double x = view->GetElement(0, a), y = view->GetElement(1, a);
            const QPointF tip = origin + QPointF(x, -y) * kAxisLength;
            p.setPen(QPen(colours[a], 2));
            p.drawLine(origin, tip);
            p.drawText(QRectF(tip + QPointF(x, -y) * 7 - QPointF(6, 7), QSizeF(12, 14)), Qt::AlignCenter,
                QString::fromLatin1(names[a]));
        }
        // One length for every cell's bar (figures compare at a glance), drawn at each cell's scale.
        const double metres = scaleBarMetres();
        const QRectF bar = scaleBarRect(c);
        const double px = bar.width();
        const QPointF a = bar.bottomLeft(), b = bar.bottomRight();
        p.setPen(QPen(QColor(50, 50, 55), 2));
        p.drawLine(a, b);
        p.drawLine(a + QPointF(0, -4), a + QPointF(0, 4));
        p.drawLine(b + QPointF(0, -4), b + QPointF(0, 4));
        p.drawText(QRectF(a.x(), a.y() - 20, std::max(px, 60.0), 16), Qt::AlignLeft | Qt::AlignBottom,
            QStringLiteral("%1 m").arg(metres, 0, 'g', 3));
        p.setFont(q->font());
    }
    // VTK viewports (normalised, bottom-left origin) from the cell rectangles.
    void layoutCells()
    {
        const double w = std::max(1, q->width()), h = std::max(1, q->height());
        for (int i = 0; i < int(cells.size()); ++i) {
            const QRect r = cellRect(i);
            cells[std::size_t(i)]->renderer()->SetViewport(
                r.left() / w, 1.0 - (r.bottom() + 1) / h, (r.right() + 1) / w, 1.0 - r.top() / h);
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
        for (const QRect& gap : gapRects(q->size(), int(cells.size())))
            fill(gap, kGapColour);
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
        s.renderer()->SetUseFXAA(fxaa && !playing);
        window->AddRenderer(s.renderer());
        assignCameras();
    }
    // (cell, index in cell) of a global clip index; cell -1 when out of range.
    std::pair<int, int> locate(int index) const
    {
        if (index < 0)
            return { -1, -1 };
        for (int c = 0; c < int(cells.size()); ++c) {
            const int n = cells[std::size_t(c)]->clipCount();
            if (index < n)
                return { c, index };
            index -= n;
        }
        return { -1, -1 };
    }
    int globalIndex(int cell, int local) const
    {
        int base = 0;
        for (int c = 0; c < cell; ++c)
            base += cells[std::size_t(c)]->clipCount();
        return base + local;
    }
    // VTK renders at this fraction of the widget's pixels (the blit scales it up): 1, or
    // kPlaybackScale while playing (Blender's resolution divider during playback, for llvmpipe).
    double renderScale() const { return playing && playbackScale < 1.0 ? playbackScale : 1.0; }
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
    vtkSmartPointer<vtkGenericRenderWindowInteractor> interactor
        = vtkSmartPointer<vtkGenericRenderWindowInteractor>::New();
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
    QString stamp;
    // The VTK button a Qt press was mapped to (so its release matches).
    unsigned long pressedVtkButton = 0;
};

void SceneView::Impl::onVtkEvent(vtkObject*, unsigned long event, void* data)
{
    switch (event) {
    case vtkCommand::WindowMakeCurrentEvent:
        // Only when needed: re-binding Qt's FBO on each of VTK's MakeCurrent calls breaks VTK's own
        // framebuffers (their bindings would point at Qt's FBO mid-render).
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
    default: break;
    }
}

SceneView::SceneView(QWidget* parent)
    : QOpenGLWidget(parent)
    , m_impl(std::make_unique<Impl>(this))
{
    vtkMsOutputWindow::Install();
    setFormat(surfaceFormat());
    setFocusPolicy(Qt::StrongFocus);
    setMinimumSize(160, 120);

    vtkGenericOpenGLRenderWindow* w = m_impl->window;
    m_impl->addCell();
    w->SetReadyForRendering(false); // no GL context until initializeGL
    w->SetFrameBlitModeToNoBlit(); // paintGL blits into Qt's FBO itself
    w->SetMultiSamples(0); // MSAA costs ~3x on llvmpipe; FXAA smooths instead
    for (unsigned long ev :
        { vtkCommand::WindowMakeCurrentEvent, vtkCommand::WindowIsCurrentEvent, vtkCommand::WindowFrameEvent })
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
    // Disconnect first: ~QOpenGLWidget destroys the context after this destructor, and the
    // aboutToBeDestroyed handler would then run on a half-destroyed view.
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
    if (cells == gridSize())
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
    // Every cell's aspect changed: frame them all again.
    m_impl->frameAll();
    update();
}

int SceneView::gridSize() const
{
    return int(m_impl->cells.size());
}

QSize SceneView::gridShape() const
{
    return render::gridShape(gridSize());
}

int SceneView::cellAt(const QPoint& pos) const
{
    return render::cellAt(size(), gridSize(), pos);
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

int SceneView::activeCell() const
{
    return m_impl->active;
}

int SceneView::cellClipCount(int cell) const
{
    return cell >= 0 && cell < gridSize() ? m_impl->cells[std::size_t(cell)]->clipCount() : 0;
}

int SceneView::clipCell(int index) const
{
    return m_impl->locate(index).first;
}

void SceneView::setLinkedCameras(bool linked)
{
    if (linked == m_impl->linked)
        return;
    m_impl->linked = linked;
    m_impl->assignCameras();
    if (linked)
        m_impl->frameAll();
    update();
}

bool SceneView::linkedCameras() const
{
    return m_impl->linked;
}

int SceneView::addClipToCell(int cell, std::shared_ptr<const SkeletonGeometry> geometry,
    std::shared_ptr<const ClipAnalysis> analysis, const QColor& colour)
{
    cell = std::clamp(cell, 0, gridSize() - 1);
    Scene& scene = *m_impl->cells[std::size_t(cell)];
    const bool first = scene.clipCount() == 0;
    const int local = scene.addClip(std::move(geometry), std::move(analysis), colour);
    if (first) {
        if (m_impl->linked) {
            if (m_impl->cameraAuto)
                m_impl->frameAll();
        } else {
            scene.frameAll(m_impl->cellAspect(cell));
        }
    }
    update();
    return m_impl->globalIndex(cell, local);
}

void SceneView::replaceClip(int index, std::shared_ptr<const SkeletonGeometry> geometry,
    std::shared_ptr<const ClipAnalysis> analysis, const QColor& colour)
{
    const auto [cell, local] = m_impl->locate(index);
    if (cell < 0)
        return;
    m_impl->cells[std::size_t(cell)]->replaceClip(local, std::move(geometry), std::move(analysis), colour);
    update();
}

void SceneView::removeClip(int index)
{
    const auto [cell, local] = m_impl->locate(index);
    if (cell < 0)
        return;
    m_impl->cells[std::size_t(cell)]->removeClip(local);
    update();
}

void SceneView::clearClips()
{
    for (auto& c : m_impl->cells)
        c->clearClips();
    update();
}

int SceneView::clipCount() const
{
    int n = 0;
    for (auto& c : m_impl->cells)
        n += c->clipCount();
    return n;
}

const io::Clip* SceneView::clip(int index) const
{
    const auto [cell, local] = m_impl->locate(index);
    return cell < 0 ? nullptr : &m_impl->cells[std::size_t(cell)]->clip(local).geometry().clip();
}

const ClipAnalysis* SceneView::clipAnalysis(int index) const
{
    const auto [cell, local] = m_impl->locate(index);
    return cell < 0 ? nullptr : &m_impl->cells[std::size_t(cell)]->clip(local).analysis();
}

int SceneView::clipFrame(int index) const
{
    const auto [cell, local] = m_impl->locate(index);
    return cell < 0 ? -1 : m_impl->cells[std::size_t(cell)]->clip(local).frame();
}

void SceneView::setClipFrames(const std::vector<int>& frames)
{
    std::size_t g = 0;
    for (auto& c : m_impl->cells) {
        for (int i = 0; i < c->clipCount() && g < frames.size(); ++i, ++g)
            c->setClipFrame(i, frames[g]);
        c->framesChanged();
    }
    m_impl->syncFollowing();
    update();
}

void SceneView::setStamp(const QString& text)
{
    if (text == m_impl->stamp)
        return;
    m_impl->stamp = text;
    update();
}

QString SceneView::stamp() const
{
    return m_impl->stamp;
}

double SceneView::scaleBarMetres(int cell) const
{
    return cell >= 0 && cell < gridSize() ? m_impl->scaleBarMetres() : 0.0;
}

QString SceneView::clipTitle(int index) const
{
    const auto [cell, local] = m_impl->locate(index);
    return cell < 0 ? QString() : m_impl->title(cell, local);
}

QRectF SceneView::clipScreenRect(int index) const
{
    const auto [cell, local] = m_impl->locate(index);
    if (cell < 0)
        return {};
    const SkeletonActor& actor = m_impl->cells[std::size_t(cell)]->clip(local);
    vtkCamera* camera = m_impl->cells[std::size_t(cell)]->renderer()->GetActiveCamera();
    vtkMatrix4x4* m = camera->GetCompositeProjectionTransformMatrix(m_impl->cellAspect(cell), -1, 1);
    const QRect r = m_impl->cellRect(cell);
    double left = INFINITY, right = -INFINITY, top = INFINITY, bottom = -INFINITY;
    const std::vector<Eigen::Vector3d>& positions = actor.jointPositions();
    for (int j : actor.geometry().drawnJoints()) {
        if (std::size_t(j) >= positions.size())
            continue;
        const Eigen::Vector3d& p = positions[std::size_t(j)];
        const double in[4] = { p.x(), p.y(), p.z(), 1.0 };
        double out[4];
        m->MultiplyPoint(in, out);
        if (out[3] <= 0)
            return QRectF(QPointF(-1e6, -1e6), QPointF(1e6, 1e6)); // behind the camera: not in view
        const double x = r.left() + 0.5 * (out[0] / out[3] + 1.0) * r.width();
        const double y = r.top() + 0.5 * (1.0 - out[1] / out[3]) * r.height();
        left = std::min(left, x);
        right = std::max(right, x);
        top = std::min(top, y);
        bottom = std::max(bottom, y);
    }
    if (!(left <= right))
        return {};
    return QRectF(QPointF(left, top), QPointF(right, bottom));
}

void SceneView::setInPlace(bool on)
{
    m_impl->inPlace = on;
    for (auto& c : m_impl->cells)
        c->setInPlace(on);
    update();
}

bool SceneView::inPlace() const
{
    return m_impl->inPlace;
}

void SceneView::setFollowRoot(bool on)
{
    if (on == m_impl->follow)
        return;
    m_impl->follow = on;
    m_impl->assignCameras();
    if (m_impl->linked)
        m_impl->frameAll(); // one camera becomes one per cell, or back
    update();
}

bool SceneView::followRoot() const
{
    return m_impl->follow;
}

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

void SceneView::setPlaybackResolution(double scale)
{
    m_impl->playbackScale = std::clamp(scale, 0.25, 1.0);
    update();
}

double SceneView::playbackResolution() const
{
    return m_impl->playbackScale;
}

bool SceneView::isPlaying() const
{
    return m_impl->playing;
}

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
        if (size[0] != std::max(1, int(std::lround(width() * scale)))
            || size[1] != std::max(1, int(std::lround(height() * scale))))
            resizeGL(width(), height());
    }
    m_impl->syncFollowing(); // the active cell's camera may have been turned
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
    default: return 0;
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
    m_impl->interactor->InvokeEvent(
        dy > 0 ? vtkCommand::MouseWheelForwardEvent : vtkCommand::MouseWheelBackwardEvent, event);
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
