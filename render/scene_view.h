#pragma once
// The 3D viewport: a QOpenGLWidget that hosts VTK's render window (reference-engineering.md 2d) and
// shows clips as skeletons on a floor. It holds a grid of 1 to 9 cells (one vtkRenderer each, all in
// the one render window: a single GL context and one blit per frame), each with its own clips, all
// driven by one clock in seconds. No VTK in this header; widgets/ uses only this API.
//
// Clip indices are global: the clips of cell 0 first, then those of cell 1, and so on.
// Camera bindings: Blender (middle = orbit, Shift+middle = pan, Ctrl+middle or wheel = zoom), Maya
// (Alt+left = orbit, Alt+middle = pan, Alt+right = zoom), and VTK's (left = orbit, Shift+left = pan,
// right = zoom). F or Home frames all.

#include "io/clip.h"
#include "render/motion_analysis.h"
#include "render/skeleton_geometry.h"

#include <QColor>
#include <QImage>
#include <QRect>
#include <QSize>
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

    static constexpr int kMaxCells = 9;
    // 1..9 cells laid out 1x1, 2x1, 3x1, 2x2, 3x2, 3x2, 3x3, 3x3, 3x3. Shrinking drops the clips of the
    // cells that go away.
    void setGridSize(int cells);
    int gridSize() const;
    // Columns and rows of the current layout.
    QSize gridShape() const;
    // The cell under a point in widget coordinates (-1 outside every cell), and a cell's rectangle.
    int cellAt(const QPoint& pos) const;
    QRect cellRect(int cell) const;
    // The cell that addClip() fills and that was last clicked.
    void setActiveCell(int cell);
    int activeCell() const;
    int cellClipCount(int cell) const;
    // Cell of a global clip index (-1 if out of range).
    int clipCell(int index) const;
    // All cells look through one camera (on) or each through its own (off, the default).
    void setLinkedCameras(bool linked);
    bool linkedCameras() const;

    // Adds a clip drawn in `colour` to the active cell and returns its global index. The clip is
    // shared, not copied, and must not change while shown. The first clip added to an empty cell
    // frames that cell's camera.
    int addClip(std::shared_ptr<const io::Clip> clip, const QColor& colour);
    int addClipToCell(int cell, std::shared_ptr<const io::Clip> clip, const QColor& colour);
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

    const io::Clip& clip(int index) const;
    const ClipAnalysis& clipAnalysis(int index) const;
    QColor clipColourAt(int index) const;
    // The frame of its own that a clip shows now (-1 if out of range).
    int clipFrame(int index) const;

    // The clock. setTime(): every clip shows its frame nearest to `seconds` by its own frame time.
    // Cheap: moves existing glyphs.
    void setTime(double seconds);
    double time() const;
    // Longest clip in seconds; the timeline's frame time (the smallest among the clips, 1/30 s without).
    double duration() const;
    double frameTime() const;
    // Timeline frames: setFrame(n) == setTime(n * frameTime()).
    void setFrame(int frame);
    int frame() const;
    // Timeline frames of the longest clip (0 without clips).
    int frameCount() const;

    // In place: root XZ translation and yaw removed. Trajectory on the floor; foot-contact discs.
    void setInPlace(bool on);
    bool inPlace() const;
    void setFollowRoot(bool on);
    bool followRoot() const;
    void setTrajectoryVisible(bool on);
    void setContactsVisible(bool on);

    // Points each camera at its cell's clips as they are at the current frame (also on F and Home);
    // linked cameras frame every clip of every cell.
    void frameAll();
    QVector3D cameraPosition() const;
    QVector3D cameraFocalPoint() const;

    // Renders the scene now and returns it in device pixels, opaque RGB32. Works on a widget that
    // was never shown (needs an X display, like every GL call here).
    QImage renderImage();

    // Clip names in the corner of each cell (on by default) and the frame around the active cell of a
    // grid (on by default; screenshots turn it off).
    void setLabelsVisible(bool on);
    void setActiveCellFrameVisible(bool on);

    // While playing, FXAA is skipped (a third of a 3x3 grid's frame time on llvmpipe) and comes back
    // on the paused frame. The timeline calls this.
    void setPlaying(bool playing);
    bool isPlaying() const;
    // Fraction of the pixels VTK renders while playing (0.25 to 1, default 1 = full resolution); the
    // image is scaled up to the widget. The paused frame is always rendered at full resolution.
    void setPlaybackResolution(double scale);
    double playbackResolution() const;

    // FXAA smoothing of edges (on by default; MSAA is off because it is ~3x slower on llvmpipe).
    void setAntiAliasing(bool on);

signals:
    void frameChanged(int frame);
    void timeChanged(double seconds);
    void activeCellChanged(int cell);
    void gridSizeChanged(int cells);
    // Clips were added or removed (duration and frame time may have changed).
    void clipsChanged();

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
