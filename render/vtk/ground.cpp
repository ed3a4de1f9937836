#include "render/vtk/ground.h"

#include <vtkActor.h>
#include <vtkCellArray.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkTexture.h>
#include <vtkUnsignedCharArray.h>

namespace ms::render {

namespace {

// One texture tile covers 2 x 2 cells of 1 m.
constexpr int kCellPixels = 64;
constexpr int kTilePixels = 2 * kCellPixels;
constexpr unsigned char kLight[3] = { 226, 228, 231 };
constexpr unsigned char kDark[3] = { 216, 219, 223 };
constexpr unsigned char kLine[3] = { 196, 200, 206 };

vtkSmartPointer<vtkTexture> makeCheckerTexture()
{
    vtkNew<vtkImageData> image;
    image->SetDimensions(kTilePixels, kTilePixels, 1);
    image->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
    auto* px = static_cast<unsigned char*>(image->GetScalarPointer());
    for (int y = 0; y < kTilePixels; ++y) {
        for (int x = 0; x < kTilePixels; ++x) {
            const bool dark = ((x / kCellPixels) + (y / kCellPixels)) % 2 == 1;
            // A two-pixel line on each cell border (one pixel either side of the seam).
            const int cx = x % kCellPixels, cy = y % kCellPixels;
            const bool line = cx == 0 || cx == kCellPixels - 1 || cy == 0 || cy == kCellPixels - 1;
            const unsigned char* c = line ? kLine : dark ? kDark : kLight;
            std::copy(c, c + 3, px + 3 * (y * kTilePixels + x));
        }
    }
    auto texture = vtkSmartPointer<vtkTexture>::New();
    texture->SetInputData(image);
    texture->InterpolateOn();
    texture->MipmapOn();
    // Anisotropic filtering sharpens the far floor but costs ~15 ms a frame on llvmpipe at 1280x720.
    texture->SetMaximumAnisotropicFiltering(1.0f);
    texture->SetWrap(vtkTexture::Repeat);
    return texture;
}

} // namespace

vtkSmartPointer<vtkActor> makeGroundActor(double halfExtent)
{
    vtkNew<vtkPoints> points;
    vtkNew<vtkFloatArray> tcoords;
    tcoords->SetNumberOfComponents(2);
    tcoords->SetName("tcoords");
    vtkNew<vtkFloatArray> normals;
    normals->SetNumberOfComponents(3);
    normals->SetName("normals");
    const double corners[4][2] = { { -1, -1 }, { 1, -1 }, { 1, 1 }, { -1, 1 } };
    for (const auto& c : corners) {
        const double x = c[0] * halfExtent, z = c[1] * halfExtent;
        points->InsertNextPoint(x, 0.0, z);
        // The texture repeats every 2 m, one tile per two cells.
        tcoords->InsertNextTuple2(x / 2.0, z / 2.0);
        normals->InsertNextTuple3(0.0, 1.0, 0.0);
    }
    vtkNew<vtkCellArray> polys;
    const vtkIdType quad[4] = { 0, 3, 2, 1 }; // counter-clockwise seen from above
    polys->InsertNextCell(4, quad);
    vtkNew<vtkPolyData> plane;
    plane->SetPoints(points);
    plane->SetPolys(polys);
    plane->GetPointData()->SetTCoords(tcoords);
    plane->GetPointData()->SetNormals(normals);

    vtkNew<vtkPolyDataMapper> mapper;
    mapper->SetInputData(plane);
    mapper->ScalarVisibilityOff();

    auto actor = vtkSmartPointer<vtkActor>::New();
    actor->SetMapper(mapper);
    actor->SetTexture(makeCheckerTexture());
    vtkProperty* p = actor->GetProperty();
    // Unlit: the floor keeps its tone as the camera orbits, and llvmpipe skips five lights per pixel.
    p->SetColor(1.0, 1.0, 1.0);
    p->LightingOff();
    actor->PickableOff();
    return actor;
}

void groundHorizonColour(double rgb[3])
{
    for (int i = 0; i < 3; ++i)
        rgb[i] = (2.0 * kLight[i] + 2.0 * kDark[i] + kLine[i]) / (5.0 * 255.0);
}

} // namespace ms::render
