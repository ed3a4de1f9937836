#pragma once
// The 3D viewport: a QOpenGLWidget that hosts VTK's render window (reference-engineering.md 2d) and
// shows clips as skeletons on a floor. No VTK in this header; widgets/ uses only this API.

#include "io/clip.h"
#include "render/skeleton_geometry.h"

#include <QColor>
#include <QImage>
#include <QOpenGLWidget>
#include <QVector3D>

#include <memory>
#include <vector>

namespace ms::render {

class SceneView : public QOpenGLWidget
{
    Q_OBJECT

public:
    explicit SceneView(QWidget* parent = nullptr);
    ~SceneView() override;

    // The OpenGL format VTK needs (3.2 core, RGBA8, depth 24, no stencil, no samples). Pass it to
    // QSurfaceFormat::setDefaultFormat() before the QApplication is constructed.
    static QSurfaceFormat surfaceFormat();

    // Adds a clip drawn in `colour` and returns its index. The clip is shared, not copied, and must not
    // change while shown. The first clip added to an empty view frames the camera.
    int addClip(std::shared_ptr<const io::Clip> clip, const QColor& colour);
    int addClip(const io::Clip& clip, const QColor& colour); // copies the clip
    // Replaces all clips; colours come from clipColour(index).
    void setClips(const std::vector<std::shared_ptr<const io::Clip>>& clips);
    void removeClip(int index);
    void clearClips();
    int clipCount() const;
    // Unit guess, scale to metres and floor offset of a clip (see SkeletonGeometry).
    DisplayScale clipScale(int index) const;
    void setClipColour(int index, const QColor& colour);
    void setClipVisible(int index, bool visible);

    // Every clip shows this frame index, clamped to its own length. Cheap: moves existing glyphs.
    void setFrame(int frame);
    int frame() const;
    // Frames of the longest clip (0 without clips).
    int frameCount() const;

    // Points the camera at all clips as they are at the current frame (also on F and Home).
    void frameAll();
    QVector3D cameraPosition() const;
    QVector3D cameraFocalPoint() const;

    // Renders the scene now and returns it in device pixels, opaque RGB32. Works on a widget that
    // was never shown (needs an X display, like every GL call here).
    QImage renderImage();

    // FXAA smoothing of edges (on by default; MSAA is off because it is ~3x slower on llvmpipe).
    void setAntiAliasing(bool on);

signals:
    void frameChanged(int frame);

protected:
    void initializeGL() override;
    void resizeGL(int w, int h) override;
    void paintGL() override;
    void mousePressEvent(QMouseEvent* event) override;
    void mouseReleaseEvent(QMouseEvent* event) override;
    void mouseMoveEvent(QMouseEvent* event) override;
    void mouseDoubleClickEvent(QMouseEvent* event) override;
    void wheelEvent(QWheelEvent* event) override;
    void keyPressEvent(QKeyEvent* event) override;

private:
    struct Impl;
    std::unique_ptr<Impl> m_impl;
};

} // namespace ms::render
