#pragma once
// Trackball-camera interaction (left = orbit, middle or Shift+left = pan, wheel/right = zoom) with
// the orbit kept upright: Y stays up and the camera stays above the floor, as animators expect.
// Internal to render/.

#include <vtkInteractorStyleTrackballCamera.h>

class vtkMsTurntableStyle : public vtkInteractorStyleTrackballCamera
{
public:
    static vtkMsTurntableStyle* New();
    vtkTypeMacro(vtkMsTurntableStyle, vtkInteractorStyleTrackballCamera);

    void Rotate() override;
    // Keys are handled by the Qt widget; VTK's defaults ('e' exits, 'w' wireframe ...) stay off.
    void OnChar() override { }
    void OnKeyPress() override { }

    /** Elevation limits in degrees (default 1 to 85: above the floor, never straight down). */
    vtkSetMacro(MinimumElevation, double);
    vtkSetMacro(MaximumElevation, double);

protected:
    vtkMsTurntableStyle() = default;
    ~vtkMsTurntableStyle() override = default;

private:
    vtkMsTurntableStyle(const vtkMsTurntableStyle&) = delete;
    void operator=(const vtkMsTurntableStyle&) = delete;

    double MinimumElevation = 1.0;
    double MaximumElevation = 85.0;
};
