#pragma once
// How the studio shows its clips: grid size, cameras and overlays. Qt Core only.

#include "render/grid_layout.h"

#include <QObject>

namespace ms::session {

class ViewOptions : public QObject
{
    Q_OBJECT

public:
    static constexpr int kMaxCells = render::kMaxCells;

    explicit ViewOptions(QObject* parent = nullptr)
        : QObject(parent)
    { }

    // 1 to kMaxCells viewports. Shrinking hides the viewports that go away; their clips come back on growing.
    void setGridSize(int cells);
    int gridSize() const { return m_grid; }
    // All viewports look through one camera.
    void setLinkedCameras(bool on) { set(m_linked, on); }
    bool linkedCameras() const { return m_linked; }
    // The camera moves with the first clip's root.
    void setFollowRoot(bool on) { set(m_follow, on); }
    bool followRoot() const { return m_follow; }
    // Root translation on the floor and yaw removed.
    void setInPlace(bool on) { set(m_inPlace, on); }
    bool inPlace() const { return m_inPlace; }
    void setTrajectoryVisible(bool on) { set(m_trajectory, on); }
    bool trajectoryVisible() const { return m_trajectory; }
    void setContactsVisible(bool on) { set(m_contacts, on); }
    bool contactsVisible() const { return m_contacts; }
    // Render a quarter of the pixels while playing (off: full resolution always).
    void setHalfResolutionWhilePlaying(bool on) { set(m_halfResolution, on); }
    bool halfResolutionWhilePlaying() const { return m_halfResolution; }

signals:
    void changed();
    void gridSizeChanged(int cells);

private:
    void set(bool& field, bool on)
    {
        if (field == on)
            return;
        field = on;
        emit changed();
    }
    int m_grid = 1;
    bool m_linked = false;
    bool m_follow = false;
    bool m_inPlace = false;
    bool m_trajectory = true;
    bool m_contacts = true;
    bool m_halfResolution = false;
};

} // namespace ms::session
