#include "render/scene_view.h"

#include "render/palette.h"
#include "render/vtk/scene.h"
#include "render/vtk/vtkMsOutputWindow.h"
#include "render/vtk/vtkMsTurntableStyle.h"

#include <QKeyEvent>
#include <QMouseEvent>
#include <QOpenGLContext>
#include <QOpenGLExtraFunctions>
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

namespace ms::render {

struct SceneView::Impl {
    explicit Impl(SceneView* view) : q(view) {}

    void onVtkEvent(vtkObject*, unsigned long event, void* data);
    void frameAll()
    {
        const double aspect = q->height() > 0 ? double(q->width()) / q->height() : 16.0 / 9.0;
        scene.frameAll(aspect);
        cameraAuto = true;
    }
    // Forwards a mouse event to the interactor in device pixels with Y flipped (VTK's origin is bottom-left).
    void setEventPosition(const QPointF& pos, Qt::KeyboardModifiers mods, bool doubleClick = false)
    {
        const QPointF p = pos * q->devicePixelRatioF();
        interactor->SetEventInformationFlipY(qRound(p.x()), qRound(p.y()), (mods & Qt::ControlModifier) ? 1 : 0,
                                             (mods & Qt::ShiftModifier) ? 1 : 0, 0, doubleClick ? 1 : 0);
    }

    SceneView* q;
    Scene scene;
    vtkSmartPointer<vtkGenericOpenGLRenderWindow> window = vtkSmartPointer<vtkGenericOpenGLRenderWindow>::New();
    vtkSmartPointer<vtkGenericRenderWindowInteractor> interactor =
        vtkSmartPointer<vtkGenericRenderWindowInteractor>::New();
    QMetaObject::Connection contextConnection;
    bool inPaint = false;
    bool cameraAuto = true; // the camera was placed by frameAll() and not moved by the user since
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
    w->AddRenderer(m_impl->scene.renderer());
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

int SceneView::addClip(std::shared_ptr<const io::Clip> clip, const QColor& colour)
{
    const bool first = m_impl->scene.clipCount() == 0;
    const int index = m_impl->scene.addClip(std::move(clip), colour);
    if (first && m_impl->cameraAuto)
        m_impl->frameAll();
    update();
    return index;
}

int SceneView::addClip(const io::Clip& clip, const QColor& colour)
{
    return addClip(std::make_shared<const io::Clip>(clip), colour);
}

void SceneView::setClips(const std::vector<std::shared_ptr<const io::Clip>>& clips)
{
    m_impl->scene.clearClips();
    for (std::size_t i = 0; i < clips.size(); ++i)
        m_impl->scene.addClip(clips[i], clipColour(int(i)));
    if (m_impl->cameraAuto)
        m_impl->frameAll();
    update();
}

void SceneView::removeClip(int index)
{
    m_impl->scene.removeClip(index);
    update();
}

void SceneView::clearClips()
{
    m_impl->scene.clearClips();
    update();
}

int SceneView::clipCount() const { return m_impl->scene.clipCount(); }

DisplayScale SceneView::clipScale(int index) const
{
    if (index < 0 || index >= clipCount())
        return {};
    return m_impl->scene.clip(index).geometry().scale();
}

void SceneView::setClipColour(int index, const QColor& colour)
{
    if (index < 0 || index >= clipCount())
        return;
    m_impl->scene.clip(index).setColour(colour);
    update();
}

void SceneView::setClipVisible(int index, bool visible)
{
    if (index < 0 || index >= clipCount())
        return;
    m_impl->scene.clip(index).setVisible(visible);
    update();
}

void SceneView::setFrame(int frame)
{
    frame = std::max(0, frame);
    if (frame == m_impl->scene.frame())
        return;
    m_impl->scene.setFrame(frame);
    update();
    emit frameChanged(frame);
}

int SceneView::frame() const { return m_impl->scene.frame(); }

int SceneView::frameCount() const
{
    int n = 0;
    for (int i = 0; i < clipCount(); ++i)
        n = std::max(n, m_impl->scene.clip(i).geometry().frameCount());
    return n;
}

void SceneView::frameAll()
{
    m_impl->frameAll();
    update();
}

QVector3D SceneView::cameraPosition() const
{
    const double* p = m_impl->scene.renderer()->GetActiveCamera()->GetPosition();
    return QVector3D(float(p[0]), float(p[1]), float(p[2]));
}

QVector3D SceneView::cameraFocalPoint() const
{
    const double* p = m_impl->scene.renderer()->GetActiveCamera()->GetFocalPoint();
    return QVector3D(float(p[0]), float(p[1]), float(p[2]));
}

QImage SceneView::renderImage()
{
    // grabFramebuffer() renders through paintGL (also when never shown) and reads the FBO back.
    return grabFramebuffer().convertToFormat(QImage::Format_RGB32);
}

void SceneView::setAntiAliasing(bool on)
{
    m_impl->scene.renderer()->SetUseFXAA(on);
    update();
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
    const int dw = qRound(w * dpr), dh = qRound(h * dpr);
    m_impl->interactor->UpdateSize(dw, dh);
    m_impl->window->SetSize(dw, dh);
    m_impl->window->SetDPI(qRound(72 * dpr));
    if (m_impl->cameraAuto)
        m_impl->frameAll(); // keep the automatic framing right for the new aspect
}

void SceneView::paintGL()
{
    vtkGenericOpenGLRenderWindow* w = m_impl->window;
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
    // Alpha := 1 so that grabs and compositors never see a translucent viewport.
    f->glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_TRUE);
    f->glClearColor(0.0f, 0.0f, 0.0f, 1.0f);
    f->glClear(GL_COLOR_BUFFER_BIT);
    f->glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    if (scissor)
        f->glEnable(GL_SCISSOR_TEST);
    w->GetState()->ResetFramebufferBindings();
}

void SceneView::mousePressEvent(QMouseEvent* event)
{
    m_impl->cameraAuto = false;
    m_impl->setEventPosition(event->position(), event->modifiers());
    switch (event->button()) {
    case Qt::LeftButton: m_impl->interactor->InvokeEvent(vtkCommand::LeftButtonPressEvent, event); break;
    case Qt::MiddleButton: m_impl->interactor->InvokeEvent(vtkCommand::MiddleButtonPressEvent, event); break;
    case Qt::RightButton: m_impl->interactor->InvokeEvent(vtkCommand::RightButtonPressEvent, event); break;
    default: break;
    }
    event->accept();
}

void SceneView::mouseReleaseEvent(QMouseEvent* event)
{
    m_impl->setEventPosition(event->position(), event->modifiers());
    switch (event->button()) {
    case Qt::LeftButton: m_impl->interactor->InvokeEvent(vtkCommand::LeftButtonReleaseEvent, event); break;
    case Qt::MiddleButton: m_impl->interactor->InvokeEvent(vtkCommand::MiddleButtonReleaseEvent, event); break;
    case Qt::RightButton: m_impl->interactor->InvokeEvent(vtkCommand::RightButtonReleaseEvent, event); break;
    default: break;
    }
    event->accept();
}

void SceneView::mouseMoveEvent(QMouseEvent* event)
{
    m_impl->setEventPosition(event->position(), event->modifiers());
    m_impl->interactor->InvokeEvent(vtkCommand::MouseMoveEvent, event);
    event->accept();
}

void SceneView::mouseDoubleClickEvent(QMouseEvent* event)
{
    // Treated as a press (VTK sees the repeat flag), so a quick second click still starts a drag.
    m_impl->cameraAuto = false;
    m_impl->setEventPosition(event->position(), event->modifiers(), true);
    if (event->button() == Qt::LeftButton)
        m_impl->interactor->InvokeEvent(vtkCommand::LeftButtonPressEvent, event);
    event->accept();
}

void SceneView::wheelEvent(QWheelEvent* event)
{
    const int dy = event->angleDelta().y();
    if (dy == 0) {
        event->ignore();
        return;
    }
    m_impl->cameraAuto = false;
    m_impl->setEventPosition(event->position(), event->modifiers());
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
