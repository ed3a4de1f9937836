#pragma once
// The floor: a plane at y = 0 with a subtle 1 m checker, mip-mapped so it fades evenly with distance.
// Internal to render/.

#include <vtkSmartPointer.h>

class vtkActor;

namespace ms::render {

// A square of side 2 * halfExtent metres centred on the origin.
vtkSmartPointer<vtkActor> makeGroundActor(double halfExtent);

// The floor's average tone far away, so the background's lower colour can meet it at the horizon.
void groundHorizonColour(double rgb[3]);

} // namespace ms::render
