#pragma once
// The VTK scene behind a SceneView: renderer, lights, floor, one SkeletonActor per clip, and the
// camera rules an animator expects (a 3/4 view from the character's left, about 4 m away). Knows
// nothing about Qt's GL plumbing, so several Scenes share one render window. Internal to render/.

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

class Scene
{
public:
    Scene();
    ~Scene();
    Scene(const Scene&) = delete;
    Scene& operator=(const Scene&) = delete;

    vtkRenderer* renderer() const { return m_renderer; }

    int addClip(std::shared_ptr<const SkeletonGeometry> geometry, std::shared_ptr<const ClipAnalysis> analysis,
        const QColor& colour);
    void removeClip(int index);
    // Another clip in place of clip `index`, at its frame, the camera left where it is.
    void replaceClip(int index, std::shared_ptr<const SkeletonGeometry> geometry,
        std::shared_ptr<const ClipAnalysis> analysis, const QColor& colour);
    void clearClips();
    int clipCount() const { return int(m_clips.size()); }
    SkeletonActor& clip(int index) { return *m_clips[std::size_t(index)]; }
    const SkeletonActor& clip(int index) const { return *m_clips[std::size_t(index)]; }

    // Clip `index` shows `frame` (clamped to its length); call framesChanged() after a batch of these.
    void setClipFrame(int index, int frame);
    // Moves a following camera along with the first clip.
    void framesChanged() { applyFollow(); }

    void setInPlace(bool inPlace);
    void setTrajectoryVisible(bool visible);
    void setContactsVisible(bool visible);
    // Follow the root: each setTime() moves the camera along with the first clip's centre joint (on
    // the floor plane only). `drivesCamera` false when another Scene shares and moves this camera.
    void setFollowRoot(bool follow, bool drivesCamera = true);

    // Box around every drawn joint of the whole motion of every clip; at the current frame only when
    // in place or following the root (the camera then stays with the figures). Empty without clips.
    Eigen::AlignedBox3d bounds() const;

    // C6 camera: perspective 45 deg, looking at the first clip's left side from slightly in front and
    // above, target at the middle of the figures, at least 4 m away and far enough to fit them all.
    // `aspect` is width / height of the viewport.
    void frameAll(double aspect);
    // The same rule for a given box and side axis (linked cameras frame every cell's clips at once).
    void frameBox(double aspect, const Eigen::AlignedBox3d& box, const Eigen::Vector3d& left);
    // Where the camera follows: the first clip's centre joint at its current frame; false without clips.
    bool followPoint(Eigen::Vector3d& out) const;
    // The camera was placed from outside (linked cameras that follow): the next frame moves it from here.
    void resetFollowAnchor();
    // Left axis of the first clip at the current frame (+X without clips).
    Eigen::Vector3d leftAxis() const;

private:
    vtkNew<vtkRenderer> m_renderer;
    vtkNew<vtkLightKit> m_lights;
    vtkSmartPointer<vtkActor> m_ground;
    std::vector<std::unique_ptr<SkeletonActor>> m_clips;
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
