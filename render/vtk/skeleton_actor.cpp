#include "render/vtk/skeleton_actor.h"

#include <algorithm>
#include <array>

#include <vtkActor.h>
#include <vtkAlgorithm.h>
#include <vtkAlgorithmOutput.h>
#include <vtkCellArray.h>
#include <vtkCylinderSource.h>
#include <vtkDoubleArray.h>
#include <vtkGlyph3DMapper.h>
#include <vtkMatrix4x4.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkPolyLine.h>
#include <vtkProperty.h>
#include <vtkRegularPolygonSource.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkSphereSource.h>
#include <vtkTransform.h>
#include <vtkTransformPolyDataFilter.h>
#include <vtkUnsignedCharArray.h>

namespace ms::render {

namespace {

// Shadow colour: a darker floor tone, drawn unlit (opaque, so overlapping glyphs stay even).
constexpr double kShadowGrey[3] = { 0.58, 0.59, 0.61 };
// Shadows sit this far above the floor (metres) to stay clear of depth fighting.
constexpr double kShadowLift = 0.003;
// The trajectory and the contact discs sit a little higher still.
constexpr double kTrajectoryLift = 0.012;
constexpr double kMarkerLift = 0.009;
constexpr double kMarkerRadius = 0.075; // metres

// The right side a shade darker than the clip colour (left and centre keep it), so crossing limbs
// separate and mirrored mappings show.
QColor tint(const QColor& colour, BodySide side)
{
    return side == BodySide::Right ? colour.darker(135) : colour;
}

void fillColours(vtkUnsignedCharArray* out, const QColor& colour, const std::vector<BodySide>& sides)
{
    out->SetNumberOfTuples(vtkIdType(sides.size()));
    for (std::size_t i = 0; i < sides.size(); ++i) {
        const QColor c = tint(colour, sides[i]);
        const std::array<unsigned char, 3> rgb { uchar(c.red()), uchar(c.green()), uchar(c.blue()) };
        out->SetTypedTuple(vtkIdType(i), rgb.data());
    }
    out->Modified();
}

void setMaterial(vtkActor* actor)
{
    vtkProperty* p = actor->GetProperty();
    p->SetAmbient(0.12);
    p->SetDiffuse(0.85);
    p->SetSpecular(0.35);
    p->SetSpecularPower(30.0);
    p->SetInterpolationToPhong();
    p->BackfaceCullingOn(); // closed shapes: spheres cap every open cylinder end
}

void setShadowMaterial(vtkActor* actor)
{
    vtkProperty* p = actor->GetProperty();
    p->SetColor(kShadowGrey[0], kShadowGrey[1], kShadowGrey[2]);
    p->LightingOff();
    p->BackfaceCullingOn(); // flattened, the upper halves alone cover the footprint
}

} // namespace

SkeletonActor::SkeletonActor(std::shared_ptr<const SkeletonGeometry> geometry,
    std::shared_ptr<const ClipAnalysis> analysis, const QColor& colour)
    : m_geometry(std::move(geometry))
    , m_analysis(std::move(analysis))
    , m_colour(colour)
{
    // Unit cylinder along +X (the glyph mapper's direction axis), centred, radius 1; the joint spheres
    // cap it. Triangle count is the main per-clip cost on llvmpipe, so the shadows get coarser copies.
    auto cylinderAlongX = [](int resolution) {
        vtkNew<vtkCylinderSource> cylinder;
        cylinder->SetRadius(1.0);
        cylinder->SetHeight(1.0);
        cylinder->SetResolution(resolution);
        cylinder->CappingOff();
        vtkNew<vtkTransform> toX;
        toX->RotateZ(-90.0);
        auto filter = vtkSmartPointer<vtkTransformPolyDataFilter>::New();
        filter->SetInputConnection(cylinder->GetOutputPort());
        filter->SetTransform(toX);
        return filter;
    };
    auto unitSphere = [](int theta, int phi) {
        auto sphere = vtkSmartPointer<vtkSphereSource>::New();
        sphere->SetRadius(1.0);
        sphere->SetThetaResolution(theta);
        sphere->SetPhiResolution(phi);
        return sphere;
    };
    const auto bone = cylinderAlongX(16), boneShadow = cylinderAlongX(8);
    const auto joint = unitSphere(14, 10), jointShadow = unitSphere(10, 5);

    const std::size_t boneCount = m_geometry->bones().size();
    const std::size_t jointCount = m_geometry->drawnJoints().size();

    m_bonePoints->SetDataTypeToDouble();
    m_bonePoints->SetNumberOfPoints(vtkIdType(boneCount));
    m_boneDirections->SetName("direction");
    m_boneDirections->SetNumberOfComponents(3);
    m_boneDirections->SetNumberOfTuples(vtkIdType(boneCount));
    m_boneScales->SetName("scale");
    m_boneScales->SetNumberOfComponents(3);
    m_boneScales->SetNumberOfTuples(vtkIdType(boneCount));
    m_boneData->SetPoints(m_bonePoints);
    m_boneData->GetPointData()->AddArray(m_boneDirections);
    m_boneData->GetPointData()->AddArray(m_boneScales);
    m_boneColours->SetName("colour");
    m_boneColours->SetNumberOfComponents(3);
    m_boneData->GetPointData()->AddArray(m_boneColours);

    m_jointPoints->SetDataTypeToDouble();
    m_jointPoints->SetNumberOfPoints(vtkIdType(jointCount));
    vtkNew<vtkDoubleArray> jointScales; // radii never change: set once
    jointScales->SetName("scale");
    jointScales->SetNumberOfComponents(1);
    jointScales->SetNumberOfTuples(vtkIdType(jointCount));
    for (std::size_t i = 0; i < jointCount; ++i)
        jointScales->SetValue(vtkIdType(i), m_geometry->jointRadii()[i]);
    m_jointData->SetPoints(m_jointPoints);
    m_jointData->GetPointData()->AddArray(jointScales);
    m_jointColours->SetName("colour");
    m_jointColours->SetNumberOfComponents(3);
    m_jointData->GetPointData()->AddArray(m_jointColours);

    auto setUpBones = [&](vtkGlyph3DMapper* m, vtkAlgorithm* source) {
        m->SetInputData(m_boneData);
        m->SetSourceConnection(source->GetOutputPort());
        m->SetOrientationArray("direction");
        m->SetOrientationModeToDirection();
        m->OrientOn();
        m->SetScaleArray("scale");
        m->SetScaleModeToScaleByVectorComponents();
        m->ScalingOn();
        m->ClampingOff();
        m->ScalarVisibilityOff();
    };
    auto setUpJoints = [&](vtkGlyph3DMapper* m, vtkAlgorithm* source) {
        m->SetInputData(m_jointData);
        m->SetSourceConnection(source->GetOutputPort());
        m->SetScaleArray("scale");
        m->SetScaleModeToScaleByMagnitude();
        m->ScalingOn();
        m->ClampingOff();
        m->OrientOff();
        m->ScalarVisibilityOff();
    };
    setUpBones(m_boneMapper, bone);
    setUpBones(m_boneShadowMapper, boneShadow);
    setUpJoints(m_jointMapper, joint);
    setUpJoints(m_jointShadowMapper, jointShadow);
    // Colours per instance (tinted per side); the shadows keep their actor's flat colour.
    for (vtkGlyph3DMapper* m : { m_boneMapper.Get(), m_jointMapper.Get() }) {
        m->ScalarVisibilityOn();
        m->SetScalarModeToUsePointFieldData();
        m->SelectColorArray("colour");
        m->SetColorModeToDirectScalars();
    }
    setMaterial(m_bones);
    setMaterial(m_joints);

    m_bones->SetMapper(m_boneMapper);
    m_joints->SetMapper(m_jointMapper);
    m_boneShadow->SetMapper(m_boneShadowMapper);
    m_jointShadow->SetMapper(m_jointShadowMapper);
    setColour(colour);
    setShadowMaterial(m_boneShadow);
    setShadowMaterial(m_jointShadow);

    // Planar projection straight down: y := lift. Cheap and enough to judge ground contact.
    m_flatten->Identity();
    m_flatten->SetElement(1, 1, 0.0);
    m_flatten->SetElement(1, 3, kShadowLift);
    m_boneShadow->SetUserMatrix(m_flatten);
    m_jointShadow->SetUserMatrix(m_flatten);
    m_boneShadow->PickableOff();
    m_jointShadow->PickableOff();

    // Root trajectory: the centre joint's path projected onto the floor, at most ~2000 points.
    {
        const std::vector<Eigen::Vector3d>& path = m_analysis->rootPath;
        const std::size_t step = std::max<std::size_t>(1, path.size() / 2000);
        vtkNew<vtkPoints> points;
        for (std::size_t i = 0; i < path.size(); i += step)
            points->InsertNextPoint(path[i].x(), kTrajectoryLift, path[i].z());
        if (!path.empty() && (path.size() - 1) % step != 0)
            points->InsertNextPoint(path.back().x(), kTrajectoryLift, path.back().z());
        vtkNew<vtkCellArray> lines;
        lines->InsertNextCell(points->GetNumberOfPoints());
        for (vtkIdType i = 0; i < points->GetNumberOfPoints(); ++i)
            lines->InsertCellPoint(i);
        vtkNew<vtkPolyData> data;
        data->SetPoints(points);
        data->SetLines(lines);
        vtkNew<vtkPolyDataMapper> mapper;
        mapper->SetInputData(data);
        m_trajectory->SetMapper(mapper);
        m_trajectory->GetProperty()->LightingOff();
        m_trajectory->GetProperty()->SetLineWidth(2.0f);
        m_trajectory->PickableOff();
    }
    // Contact discs, one per foot joint, flat on the floor.
    for (std::size_t k = 0; k < m_analysis->contacts.feet.size(); ++k) {
        vtkNew<vtkRegularPolygonSource> disc;
        disc->SetNumberOfSides(20);
        disc->SetRadius(m_analysis->contacts.feet[k].kind == io::FootJoint::Toe ? 0.8 * kMarkerRadius : kMarkerRadius);
        disc->SetNormal(0.0, 1.0, 0.0);
        disc->SetCenter(0.0, 0.0, 0.0);
        vtkNew<vtkPolyDataMapper> mapper;
        mapper->SetInputConnection(disc->GetOutputPort());
        auto actor = vtkSmartPointer<vtkActor>::New();
        actor->SetMapper(mapper);
        actor->GetProperty()->LightingOff();
        actor->PickableOff();
        actor->VisibilityOff();
        m_contactMarkers.push_back(actor);
    }
    setColour(colour);

    setFrame(0);
}

SkeletonActor::~SkeletonActor() = default;

void SkeletonActor::addTo(vtkRenderer* renderer)
{
    renderer->AddActor(m_trajectory);
    renderer->AddActor(m_boneShadow);
    renderer->AddActor(m_jointShadow);
    for (auto& m : m_contactMarkers)
        renderer->AddActor(m);
    renderer->AddActor(m_bones);
    renderer->AddActor(m_joints);
}

void SkeletonActor::removeFrom(vtkRenderer* renderer)
{
    renderer->RemoveActor(m_trajectory);
    renderer->RemoveActor(m_boneShadow);
    renderer->RemoveActor(m_jointShadow);
    for (auto& m : m_contactMarkers)
        renderer->RemoveActor(m);
    renderer->RemoveActor(m_bones);
    renderer->RemoveActor(m_joints);
}

void SkeletonActor::setFrame(int frame)
{
    if (m_geometry->frameCount() > 0)
        frame = std::clamp(frame, 0, m_geometry->frameCount() - 1);
    if (frame == m_frame)
        return;
    m_frame = frame;
    m_geometry->jointPositions(frame, m_positions, m_scratch);
    if (m_positions.empty())
        return;
    if (m_inPlace) {
        const int centre = m_geometry->centreJoint();
        const double yaw
            = std::size_t(centre) < m_scratch.rotations.size() ? yawOf(m_scratch.rotations[std::size_t(centre)]) : 0.0;
        makeInPlace(m_positions, centre, yaw);
    }
    updateContactMarkers();

    const std::vector<Bone>& bones = m_geometry->bones();
    for (std::size_t i = 0; i < bones.size(); ++i) {
        const Eigen::Vector3d& a = m_positions[std::size_t(bones[i].parent)];
        const Eigen::Vector3d& b = m_positions[std::size_t(bones[i].child)];
        const Eigen::Vector3d mid = 0.5 * (a + b);
        Eigen::Vector3d dir = b - a;
        const double length = dir.norm();
        if (length < 1e-9)
            dir = Eigen::Vector3d::UnitY();
        m_bonePoints->SetPoint(vtkIdType(i), mid.data());
        m_boneDirections->SetTuple(vtkIdType(i), dir.data());
        const double r = bones[i].radius;
        const double scale[3] = { std::max(length, 1e-6), r, r };
        m_boneScales->SetTuple(vtkIdType(i), scale);
    }
    const std::vector<int>& joints = m_geometry->drawnJoints();
    for (std::size_t i = 0; i < joints.size(); ++i)
        m_jointPoints->SetPoint(vtkIdType(i), m_positions[std::size_t(joints[i])].data());

    m_bonePoints->Modified();
    m_boneDirections->Modified();
    m_boneScales->Modified();
    m_boneData->Modified();
    m_jointPoints->Modified();
    m_jointData->Modified();
}

void SkeletonActor::setColour(const QColor& colour)
{
    m_colour = colour;
    std::vector<BodySide> boneSides;
    for (const Bone& b : m_geometry->bones())
        boneSides.push_back(b.side);
    fillColours(m_boneColours, colour, boneSides);
    fillColours(m_jointColours, colour, m_geometry->jointSides());
    m_boneData->Modified();
    m_jointData->Modified();
    const QColor path = colour.darker(115);
    m_trajectory->GetProperty()->SetColor(path.redF(), path.greenF(), path.blueF());
    for (std::size_t k = 0; k < m_contactMarkers.size(); ++k) {
        // Left discs in the clip colour, right ones darker (as the bones): which foot is planted shows.
        const QColor c
            = m_analysis->contacts.feet[k].side == io::NameSide::Right ? colour.darker(160) : colour.darker(120);
        m_contactMarkers[k]->GetProperty()->SetColor(c.redF(), c.greenF(), c.blueF());
    }
}

void SkeletonActor::setVisible(bool visible)
{
    m_visible = visible;
    for (vtkActor* a : { m_bones.Get(), m_joints.Get(), m_boneShadow.Get(), m_jointShadow.Get() })
        a->SetVisibility(visible);
    updateOverlayVisibility();
}

void SkeletonActor::setInPlace(bool inPlace)
{
    if (inPlace == m_inPlace)
        return;
    m_inPlace = inPlace;
    const int frame = m_frame;
    m_frame = -1; // force the pose update
    setFrame(std::max(0, frame));
    updateOverlayVisibility();
}

void SkeletonActor::setTrajectoryVisible(bool visible)
{
    m_showTrajectory = visible;
    updateOverlayVisibility();
}

void SkeletonActor::setContactsVisible(bool visible)
{
    m_showContacts = visible;
    updateContactMarkers();
}

void SkeletonActor::updateOverlayVisibility()
{
    m_trajectory->SetVisibility(m_visible && m_showTrajectory && !m_inPlace);
    updateContactMarkers();
}

void SkeletonActor::updateContactMarkers()
{
    for (std::size_t k = 0; k < m_contactMarkers.size(); ++k) {
        const io::FootTrack& t = m_analysis->contacts.feet[k];
        const bool on = m_visible && m_showContacts && m_frame >= 0 && std::size_t(m_frame) < t.contact.size()
            && t.contact[std::size_t(m_frame)] && std::size_t(t.joint) < m_positions.size();
        m_contactMarkers[k]->SetVisibility(on);
        if (on) {
            const Eigen::Vector3d& p = m_positions[std::size_t(t.joint)];
            m_contactMarkers[k]->SetPosition(p.x(), kMarkerLift, p.z());
        }
    }
}

} // namespace ms::render
