#include "render/vtk/scene.h"

#include "render/vtk/ground.h"

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkLightKit.h>
#include <vtkRenderer.h>

#include <cmath>

namespace ms::render {

namespace {

constexpr double kViewAngle = 45.0; // degrees, vertical
constexpr double kDefaultDistance = 3.6; // metres for one character (C6: about 4)
constexpr double kElevation = 0.33; // radians above the horizontal
constexpr double kAzimuthFromSide = 0.5; // radians from the side toward the front (a 3/4 view)
constexpr double kGroundHalfExtent = 40.0; // metres
constexpr double kBackgroundTop[3] = { 0.96, 0.97, 0.985 };

} // namespace

Scene::Scene()
{
    // A light gradient that meets the floor's far tone at the horizon.
    double bottom[3];
    groundHorizonColour(bottom);
    m_renderer->GradientBackgroundOn();
    m_renderer->SetBackground(bottom);
    m_renderer->SetBackground2(kBackgroundTop[0], kBackgroundTop[1], kBackgroundTop[2]);
    m_renderer->SetBackgroundAlpha(1.0); // opaque image: SceneView needs no alpha pass

    // Key, fill, back and head lights that follow the camera: shapes read in depth from any side.
    m_lights->SetKeyLightIntensity(0.95);
    m_lights->SetKeyLightWarmth(0.56);
    m_lights->SetKeyToFillRatio(3.0);
    m_lights->SetKeyToHeadRatio(6.0);
    m_lights->SetKeyToBackRatio(3.0);
    m_lights->AddLightsToRenderer(m_renderer);

    m_ground = makeGroundActor(kGroundHalfExtent);
    m_renderer->AddActor(m_ground);

    vtkCamera* camera = m_renderer->GetActiveCamera();
    camera->SetViewAngle(kViewAngle);
    camera->ParallelProjectionOff();
    frameAll(16.0 / 9.0);
}

Scene::~Scene() = default;

int Scene::addClip(std::shared_ptr<const SkeletonGeometry> geometry, std::shared_ptr<const ClipAnalysis> analysis,
    const QColor& colour)
{
    m_clips.push_back(std::make_unique<SkeletonActor>(std::move(geometry), std::move(analysis), colour));
    SkeletonActor& actor = *m_clips.back();
    actor.setInPlace(m_inPlace);
    actor.setTrajectoryVisible(m_showTrajectory);
    actor.setContactsVisible(m_showContacts);
    actor.addTo(m_renderer);
    m_haveFollowAnchor = false;
    return int(m_clips.size()) - 1;
}

void Scene::replaceClip(int index, std::shared_ptr<const SkeletonGeometry> geometry,
    std::shared_ptr<const ClipAnalysis> analysis, const QColor& colour)
{
    if (index < 0 || index >= clipCount())
        return;
    auto actor = std::make_unique<SkeletonActor>(std::move(geometry), std::move(analysis), colour);
    actor->setInPlace(m_inPlace);
    actor->setTrajectoryVisible(m_showTrajectory);
    actor->setContactsVisible(m_showContacts);
    actor->setFrame(m_clips[std::size_t(index)]->frame());
    m_clips[std::size_t(index)]->removeFrom(m_renderer);
    actor->addTo(m_renderer);
    m_clips[std::size_t(index)] = std::move(actor);
    m_haveFollowAnchor = false;
}

void Scene::removeClip(int index)
{
    if (index < 0 || index >= clipCount())
        return;
    m_clips[std::size_t(index)]->removeFrom(m_renderer);
    m_clips.erase(m_clips.begin() + index);
    m_haveFollowAnchor = false;
}

void Scene::clearClips()
{
    for (auto& c : m_clips)
        c->removeFrom(m_renderer);
    m_clips.clear();
    m_haveFollowAnchor = false;
}

void Scene::setClipFrame(int index, int frame)
{
    if (index >= 0 && index < clipCount())
        m_clips[std::size_t(index)]->setFrame(frame);
}

void Scene::setInPlace(bool inPlace)
{
    m_inPlace = inPlace;
    for (auto& c : m_clips)
        c->setInPlace(inPlace);
    m_haveFollowAnchor = false;
}

void Scene::setTrajectoryVisible(bool visible)
{
    m_showTrajectory = visible;
    for (auto& c : m_clips)
        c->setTrajectoryVisible(visible);
}

void Scene::setContactsVisible(bool visible)
{
    m_showContacts = visible;
    for (auto& c : m_clips)
        c->setContactsVisible(visible);
}

void Scene::setFollowRoot(bool follow, bool drivesCamera)
{
    m_follow = follow;
    m_followDrivesCamera = drivesCamera;
    m_haveFollowAnchor = false;
    applyFollow();
}

void Scene::applyFollow()
{
    Eigen::Vector3d now = Eigen::Vector3d::Zero();
    if (!m_follow || !m_followDrivesCamera || !followPoint(now))
        return;
    if (m_haveFollowAnchor) {
        Eigen::Vector3d delta = now - m_followAnchor;
        delta.y() = 0.0;
        vtkCamera* camera = m_renderer->GetActiveCamera();
        double p[3], f[3];
        camera->GetPosition(p);
        camera->GetFocalPoint(f);
        camera->SetPosition(p[0] + delta.x(), p[1], p[2] + delta.z());
        camera->SetFocalPoint(f[0] + delta.x(), f[1], f[2] + delta.z());
        m_renderer->ResetCameraClippingRange();
    }
    m_followAnchor = now;
    m_haveFollowAnchor = true;
}

bool Scene::followPoint(Eigen::Vector3d& out) const
{
    if (m_clips.empty())
        return false;
    const SkeletonActor& first = *m_clips.front();
    const std::size_t centre = std::size_t(first.geometry().centreJoint());
    if (centre >= first.jointPositions().size())
        return false;
    out = first.jointPositions()[centre];
    return true;
}

void Scene::resetFollowAnchor()
{
    m_haveFollowAnchor = followPoint(m_followAnchor);
}

Eigen::AlignedBox3d Scene::bounds() const
{
    Eigen::AlignedBox3d box;
    for (const auto& c : m_clips) {
        if (!m_inPlace && !m_follow) {
            box.extend(c->analysis().motionBounds);
            continue;
        }
        const std::vector<Eigen::Vector3d>& p = c->jointPositions();
        for (int j : c->geometry().drawnJoints())
            if (std::size_t(j) < p.size())
                box.extend(p[std::size_t(j)]);
    }
    return box;
}

Eigen::Vector3d Scene::leftAxis() const
{
    if (m_clips.empty())
        return Eigen::Vector3d::UnitX();
    return m_clips.front()->geometry().leftAxis(m_clips.front()->jointPositions());
}

void Scene::frameAll(double aspect)
{
    frameBox(aspect, bounds(), leftAxis());
}

void Scene::frameBox(double aspect, const Eigen::AlignedBox3d& box, const Eigen::Vector3d& left)
{
    Eigen::Vector3d target(0.0, 0.9, 0.0);
    double radius = 1.0;
    if (!box.isEmpty()) {
        target = box.center();
        target.y() = std::max(target.y(), 0.3);
        radius = std::max(0.5 * box.diagonal().norm(), 0.5);
    }
    m_haveFollowAnchor = false;
    // Facing = left x up (a character facing +Z has its left hand at +X).
    const Eigen::Vector3d up = Eigen::Vector3d::UnitY();
    const Eigen::Vector3d forward = left.cross(up).normalized();
    const Eigen::Vector3d horizontal = std::cos(kAzimuthFromSide) * left + std::sin(kAzimuthFromSide) * forward;
    const Eigen::Vector3d direction = std::cos(kElevation) * horizontal + std::sin(kElevation) * up;

    // Fit the bounding sphere into the narrower of the two view angles.
    const double vHalf = 0.5 * kViewAngle * io::kPi / 180.0;
    const double hHalf = std::atan(std::tan(vHalf) * std::max(aspect, 0.1));
    const double fit = 1.15 * radius / std::sin(std::min(vHalf, hHalf));
    const double distance = std::max(kDefaultDistance, fit);

    const Eigen::Vector3d eye = target + distance * direction;
    vtkCamera* camera = m_renderer->GetActiveCamera();
    camera->SetFocalPoint(target.data());
    camera->SetPosition(eye.data());
    camera->SetViewUp(0.0, 1.0, 0.0);
    m_renderer->ResetCameraClippingRange();
    applyFollow(); // re-anchor
}

} // namespace ms::render
