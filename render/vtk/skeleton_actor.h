#pragma once
// VTK side of one clip: bones and joints as instanced glyphs plus a flattened copy as a contact
// shadow. Internal to render/ (included only by render/*.cpp).

#include "render/motion_analysis.h"
#include "render/skeleton_geometry.h"

#include <QColor>

#include <vtkNew.h>
#include <vtkSmartPointer.h>

#include <memory>
#include <vector>

class vtkActor;
class vtkDoubleArray;
class vtkUnsignedCharArray;
class vtkGlyph3DMapper;
class vtkMatrix4x4;
class vtkPoints;
class vtkPolyData;
class vtkRenderer;

namespace ms::render {

class SkeletonActor
{
public:
    // `analysis` is the clip's, computed once when it was loaded (analyseClip()).
    SkeletonActor(std::shared_ptr<const SkeletonGeometry> geometry, std::shared_ptr<const ClipAnalysis> analysis,
        const QColor& colour);
    ~SkeletonActor();
    SkeletonActor(const SkeletonActor&) = delete;
    SkeletonActor& operator=(const SkeletonActor&) = delete;

    void addTo(vtkRenderer* renderer);
    void removeFrom(vtkRenderer* renderer);

    // Moves the glyphs to the pose of `frame` (clamped): one forward-kinematics pass and two small
    // array updates, no new VTK objects.
    void setFrame(int frame);
    int frame() const { return m_frame; }

    void setColour(const QColor& colour);
    QColor colour() const { return m_colour; }
    void setVisible(bool visible);
    bool visible() const { return m_visible; }

    // In place: the centre joint stays at x = z = 0 and the root's yaw is removed (see makeInPlace).
    void setInPlace(bool inPlace);
    bool inPlace() const { return m_inPlace; }
    // The root's path on the floor (hidden in place) and discs under feet in contact.
    void setTrajectoryVisible(bool visible);
    void setContactsVisible(bool visible);
    const ClipAnalysis& analysis() const { return *m_analysis; }

    const SkeletonGeometry& geometry() const { return *m_geometry; }
    // Joint positions (metres) of the current frame.
    const std::vector<Eigen::Vector3d>& jointPositions() const { return m_positions; }

private:
    void updateContactMarkers();
    void updateOverlayVisibility();

    std::shared_ptr<const SkeletonGeometry> m_geometry;
    std::shared_ptr<const ClipAnalysis> m_analysis;
    QColor m_colour;
    int m_frame = -1;
    bool m_visible = true;
    bool m_inPlace = false;
    bool m_showTrajectory = true;
    bool m_showContacts = true;
    std::vector<Eigen::Vector3d> m_positions;
    io::GlobalPose m_scratch;

    vtkNew<vtkPoints> m_bonePoints;
    vtkNew<vtkDoubleArray> m_boneDirections;
    vtkNew<vtkDoubleArray> m_boneScales;
    vtkNew<vtkUnsignedCharArray> m_boneColours;
    vtkNew<vtkUnsignedCharArray> m_jointColours;
    vtkNew<vtkPolyData> m_boneData;
    vtkNew<vtkPoints> m_jointPoints;
    vtkNew<vtkPolyData> m_jointData;
    vtkNew<vtkGlyph3DMapper> m_boneMapper;
    vtkNew<vtkGlyph3DMapper> m_jointMapper;
    // The shadows need mappers of their own: a glyph mapper caches the colour of the first actor it drew.
    vtkNew<vtkGlyph3DMapper> m_boneShadowMapper;
    vtkNew<vtkGlyph3DMapper> m_jointShadowMapper;
    vtkNew<vtkActor> m_bones;
    vtkNew<vtkActor> m_joints;
    vtkNew<vtkActor> m_boneShadow;
    vtkNew<vtkActor> m_jointShadow;
    vtkNew<vtkMatrix4x4> m_flatten;
    vtkNew<vtkActor> m_trajectory;
    std::vector<vtkSmartPointer<vtkActor>> m_contactMarkers; // one per FootTrack
};

} // namespace ms::render
