#pragma once
// The VTK scene behind a SceneView: renderer, lights, floor, one SkeletonActor per clip, and the
// camera rules of reference-field.md C6. Knows nothing about Qt's GL plumbing, so a later grid view
// can put several Scenes into one render window. Internal to render/.

#include "render/vtk/skeleton_actor.h"

#include <vtkNew.h>
#include <vtkSmartPointer.h>

#include <Eigen/Geometry>

#include <memory>
#include <vector>

class vtkActor;
class vtkLightKit;
class vtkRenderer;

namespace ms::render {

class Scene {
public:
    Scene();
    ~Scene();
    Scene(const Scene&) = delete;
    Scene& operator=(const Scene&) = delete;

    vtkRenderer* renderer() const { return m_renderer; }

    int addClip(std::shared_ptr<const io::Clip> clip, const QColor& colour);
    void removeClip(int index);
    void clearClips();
    int clipCount() const { return int(m_clips.size()); }
    SkeletonActor& clip(int index) { return *m_clips[std::size_t(index)]; }
    const SkeletonActor& clip(int index) const { return *m_clips[std::size_t(index)]; }

    // Every clip shows this frame index (clamped to its own length).
    void setFrame(int frame);
    int frame() const { return m_frame; }
    // The global clock (reference-field.md C6): each clip shows its frame nearest to `seconds`, by its
    // own frame time, so clips of different rates play together.
    void setTime(double seconds);
    double time() const { return m_time; }
    // Longest clip duration in seconds, and the smallest frame time among the clips (0 without clips).
    double duration() const;
    double minFrameTime() const;

    void setInPlace(bool inPlace);
    void setTrajectoryVisible(bool visible);
    void setContactsVisible(bool visible);
    // Follow the root: each setTime() moves the camera along with the first clip's centre joint (on
    // the floor plane only). `drivesCamera` false when another Scene shares and moves this camera.
    void setFollowRoot(bool follow, bool drivesCamera = true);

    // Box around every drawn joint at the current frame; empty when there are no clips.
    Eigen::AlignedBox3d bounds() const;

    // C6 camera: perspective 45 deg, looking at the first clip's left side from slightly in front and
    // above, target at the middle of the figures, at least 4 m away and far enough to fit them all.
    // `aspect` is width / height of the viewport.
    void frameAll(double aspect);
    // The same rule for a given box and side axis (linked cameras frame every cell's clips at once).
    void frameBox(double aspect, const Eigen::AlignedBox3d& box, const Eigen::Vector3d& left);
    // Left axis of the first clip at the current frame (+X without clips).
    Eigen::Vector3d leftAxis() const;

private:
    vtkNew<vtkRenderer> m_renderer;
    vtkNew<vtkLightKit> m_lights;
    vtkSmartPointer<vtkActor> m_ground;
    std::vector<std::unique_ptr<SkeletonActor>> m_clips;
    int m_frame = 0;
    double m_time = 0.0;
    bool m_inPlace = false;
    bool m_showTrajectory = true;
    bool m_showContacts = true;
    bool m_follow = false;
    bool m_followDrivesCamera = true;
    bool m_haveFollowAnchor = false;
    Eigen::Vector3d m_followAnchor = Eigen::Vector3d::Zero();
    void applyFollow();
};

} // namespace ms::render
