#include "vtkSegmentedRayCastConversions.h"

#include <vtkCamera.h>
#include <vtkRenderer.h>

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

} // namespace segrc
