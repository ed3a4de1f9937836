#pragma once
// The 3D viewport: a QOpenGLWidget that hosts VTK's render window and shows clips as skeletons on a
// floor. It holds a grid of 1 to 12 cells (one vtkRenderer each, all in the one render window: a single
// GL context and one blit per frame), each with its own clips. It renders and moves cameras; which
// clips are shown where, and which frame each shows, are the document's (widgets/session), so this
// view is told, never asked. No VTK in this header; widgets/ uses only this API.
//
// Clip indices are global: the clips of cell 0 first, then those of cell 1, and so on.
// Camera bindings: Blender (middle = orbit, Shift+middle = pan, Ctrl+middle or wheel = zoom), Maya
// (Alt+left = orbit, Alt+middle = pan, Alt+right = zoom), and VTK's (left = orbit, Shift+left = pan,
// right = zoom). F or Home frames all.

#include "io/clip.h"
#include "render/grid_layout.h"
#include "render/motion_analysis.h"
#include "render/skeleton_geometry.h"

#include <QColor>
#include <QImage>
#include <QOpenGLWidget>
#include <QRect>
#include <QRectF>
#include <QSize>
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

    static constexpr int kMaxCells = render::kMaxCells;
    // 1..kMaxCells cells laid out by gridShape() (render/grid_layout.h). The clips of cells that go away are
    // removed from the view (the document keeps them); every camera is framed again.
    void setGridSize(int cells);
    int gridSize() const;
    QSize gridShape() const;
    // The cell under a point in widget coordinates (-1 outside every cell), and a cell's rectangle.
    int cellAt(const QPoint& pos) const;
    QRect cellRect(int cell) const;
    // The cell that was last clicked (the main window's "active viewport").
    void setActiveCell(int cell);
    int activeCell() const;
    int cellClipCount(int cell) const;
    // Cell of a global clip index (-1 if out of range).
    int clipCell(int index) const;
    // All cells look through one camera (on) or each through its own (off, the default).
    void setLinkedCameras(bool linked);
    bool linkedCameras() const;

    // Shows a loaded clip (its geometry and analysis come from the loader) in `cell`, drawn in
    // `colour`; returns its global index. The first clip of an empty cell frames that cell's camera.
    int addClipToCell(int cell, std::shared_ptr<const SkeletonGeometry> geometry,
        std::shared_ptr<const ClipAnalysis> analysis, const QColor& colour);
    void removeClip(int index);
    // Another clip in place of the one at global `index` (a live restyle's result): same cell and
    // frame, the camera not framed again.
    void replaceClip(int index, std::shared_ptr<const SkeletonGeometry> geometry,
        std::shared_ptr<const ClipAnalysis> analysis, const QColor& colour);
    void clearClips();
    int clipCount() const;
    // The clip and analysis at a global index; null when out of range.
    const io::Clip* clip(int index) const;
    const ClipAnalysis* clipAnalysis(int index) const;

    // The frame each clip shows, by global index (the document's clock decides them).
    void setClipFrames(const std::vector<int>& frames);
    int clipFrame(int index) const; // -1 if out of range
    // Text stamped in the bottom-right corner (the timeline's frame and time), also in screenshots.
    void setStamp(const QString& text);
    QString stamp() const;

    // In place: root XZ translation and yaw removed. Trajectory on the floor; foot-contact discs.
    void setInPlace(bool on);
    bool inPlace() const;
    void setFollowRoot(bool on);
    bool followRoot() const;
    void setTrajectoryVisible(bool on);
    void setContactsVisible(bool on);

    // Points each camera at its cell's clips over their whole motion (at the current frame when in
    // place or following); linked cameras frame every clip of every cell. Also on F and Home.
    void frameAll();
    QVector3D cameraPosition() const;
    QVector3D cameraFocalPoint() const;
    // The length the floor-scale bar of `cell` measures (the same in every cell; 0 if out of range).
    double scaleBarMetres(int cell) const;
    // The title drawn over clip `index` as it fits its cell now (empty if out of range).
    QString clipTitle(int index) const;
    // Where clip `index`'s drawn joints are on screen now, in widget coordinates (empty if out of range).
    QRectF clipScreenRect(int index) const;

    // Renders the scene now and returns it in device pixels, opaque RGB32. Works on a widget that
    // was never shown (needs an X display, like every GL call here).
    QImage renderImage();

    // Clip names (with each clip's own frame) in the corner of each cell, an axis and scale marker
    // (on by default), and the frame around the active cell of a grid (on; screenshots turn it off).
    void setLabelsVisible(bool on);
    void setActiveCellFrameVisible(bool on);

    // While playing, FXAA is skipped (a third of a 3x3 grid's frame time on llvmpipe) and comes back
    // on the paused frame.
    void setPlaying(bool playing);
    bool isPlaying() const;
    // Fraction of the pixels VTK renders while playing (0.25 to 1, default 1 = full resolution); the
    // image is scaled up to the widget. The paused frame is always rendered at full resolution.
    void setPlaybackResolution(double scale);
    double playbackResolution() const;

    // FXAA smoothing of edges (on by default; MSAA is off because it is ~3x slower on llvmpipe).
    void setAntiAliasing(bool on);

signals:
    void activeCellChanged(int cell);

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
