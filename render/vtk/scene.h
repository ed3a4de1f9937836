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

    // Box around every drawn joint at the current frame; empty when there are no clips.
    Eigen::AlignedBox3d bounds() const;

    // C6 camera: perspective 45 deg, looking at the first clip's left side from slightly in front and
    // above, target at the middle of the figures, at least 4 m away and far enough to fit them all.
    // `aspect` is width / height of the viewport.
    void frameAll(double aspect);

private:
    vtkNew<vtkRenderer> m_renderer;
    vtkNew<vtkLightKit> m_lights;
    vtkSmartPointer<vtkActor> m_ground;
    std::vector<std::unique_ptr<SkeletonActor>> m_clips;
    int m_frame = 0;
};

} // namespace ms::render
