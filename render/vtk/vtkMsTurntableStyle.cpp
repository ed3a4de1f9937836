#include "render/vtk/vtkMsTurntableStyle.h"

#include <vtkCamera.h>
#include <vtkMath.h>
#include <vtkObjectFactory.h>
#include <vtkRenderWindow.h>
#include <vtkRenderWindowInteractor.h>
#include <vtkRenderer.h>

#include <algorithm>
#include <cmath>

vtkStandardNewMacro(vtkMsTurntableStyle);

void vtkMsTurntableStyle::Rotate()
{
    if (!this->CurrentRenderer)
        return;
    vtkRenderWindowInteractor* rwi = this->Interactor;
    const int dx = rwi->GetEventPosition()[0] - rwi->GetLastEventPosition()[0];
    const int dy = rwi->GetEventPosition()[1] - rwi->GetLastEventPosition()[1];
    const int* size = this->CurrentRenderer->GetRenderWindow()->GetSize();
    const double azimuth = -20.0 / std::max(1, size[0]) * dx * this->MotionFactor;
    double elevation = -20.0 / std::max(1, size[1]) * dy * this->MotionFactor;

    vtkCamera* camera = this->CurrentRenderer->GetActiveCamera();
    camera->SetViewUp(0.0, 1.0, 0.0);
    camera->Azimuth(azimuth); // about the view up through the focal point: a turntable

    // Current elevation from the direction of projection, then clamp the step.
    double dop[3];
    camera->GetDirectionOfProjection(dop);
    const double current = vtkMath::DegreesFromRadians(std::asin(std::clamp(-dop[1], -1.0, 1.0)));
    elevation = std::clamp(current + elevation, this->MinimumElevation, this->MaximumElevation) - current;
    camera->Elevation(elevation);
    camera->SetViewUp(0.0, 1.0, 0.0);

    if (this->AutoAdjustCameraClippingRange)
        this->CurrentRenderer->ResetCameraClippingRange();
    if (rwi->GetLightFollowCamera())
        this->CurrentRenderer->UpdateLightsGeometryToFollowCamera();
    rwi->Render();
}
