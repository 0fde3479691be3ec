#include "vtkSegmentedRayCastConversions.h"

#include <vtkCamera.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkPointData.h>
#include <vtkRenderer.h>
#include <vtkShortArray.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnsignedShortArray.h>

namespace segrc
{

Camera CameraFromVtk(vtkCamera* vtk, int width, int height)
{
  Camera c;
  double v[3];
  vtk->GetPosition(v);
  c.position = { v[0], v[1], v[2] };
  vtk->GetFocalPoint(v);
  c.focalPoint = { v[0], v[1], v[2] };
  vtk->GetViewUp(v);
  c.viewUp = { v[0], v[1], v[2] };
  c.viewAngle = vtk->GetViewAngle();
  c.parallel = vtk->GetParallelProjection() != 0;
  c.parallelScale = vtk->GetParallelScale();
  vtk->GetClippingRange(v);
  c.clipNear = v[0];
  c.clipFar = v[1];
  c.width = width;
  c.height = height;
  return c;
}

Camera CameraFromRenderer(vtkRenderer* renderer)
{
  int width = 0;
  int height = 0;
  int x = 0;
  int y = 0;
  renderer->GetTiledSizeAndOrigin(&width, &height, &x, &y);
  return CameraFromVtk(renderer->GetActiveCamera(), width, height);
}

void ViewDepthFromZBuffer(const Camera& camera,
                          const float* zbuffer,
                          std::size_t count,
                          std::vector<float>& depth)
{
  const double n = camera.clipNear;
  const double f = camera.clipFar;
  depth.resize(count);
  for (std::size_t p = 0; p < count; ++p)
  {
    const double d = zbuffer[p];
    if (camera.parallel)
    {
      depth[p] = static_cast<float>(n + d * (f - n));
    }
    else
    {
      // Inverse of OpenGL's perspective depth: z_ndc = ((f + n) D - 2 f n) / ((f - n) D).
      const double ndc = 2.0 * d - 1.0;
      depth[p] = static_cast<float>(2.0 * f * n / ((f + n) - ndc * (f - n)));
    }
  }
}

vtkSmartPointer<vtkImageData> ImageDataOverVolume(const Volume& image)
{
  if (image.Empty())
  {
    return nullptr;
  }
  const Grid& g = image.GetGrid();
  auto data = vtkSmartPointer<vtkImageData>::New();
  data->SetDimensions(g.dims.x, g.dims.y, g.dims.z);
  data->SetSpacing(g.spacing.x, g.spacing.y, g.spacing.z);
  data->SetOrigin(g.origin.x, g.origin.y, g.origin.z);
  double direction[9];
  for (int r = 0; r < 3; ++r)
  {
    for (int c = 0; c < 3; ++c)
    {
      direction[3 * r + c] = g.direction[c][r]; // glm is column-major
    }
  }
  data->SetDirectionMatrix(direction);
  vtkSmartPointer<vtkDataArray> scalars;
  switch (image.GetScalarType())
  {
    case ScalarType::UInt8:
      scalars = vtkSmartPointer<vtkUnsignedCharArray>::New();
      break;
    case ScalarType::Int16:
      scalars = vtkSmartPointer<vtkShortArray>::New();
      break;
    case ScalarType::UInt16:
      scalars = vtkSmartPointer<vtkUnsignedShortArray>::New();
      break;
    case ScalarType::Float32:
      scalars = vtkSmartPointer<vtkFloatArray>::New();
      break;
  }
  image.Visit(
    [&](const auto* pixels)
    {
      scalars->SetVoidArray(const_cast<void*>(static_cast<const void*>(pixels)),
                            static_cast<vtkIdType>(g.VoxelCount()),
                            1);
    });
  data->GetPointData()->SetScalars(scalars);
  return data;
}

} // namespace segrc
