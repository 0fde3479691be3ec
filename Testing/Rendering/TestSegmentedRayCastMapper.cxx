// The render delegate in a real VTK window (offscreen, Mesa under Xvfb).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <utility>
#include <vector>

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkImageActor.h>
#include <vtkImageData.h>
#include <vtkImageMapper3D.h>
#include <vtkImageProperty.h>
#include <vtkNew.h>
#include <vtkPlaneSource.h>
#include <vtkPointData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkShortArray.h>
#include <vtkSmartPointer.h>
#include <vtkUnsignedCharArray.h>
#include <vtkVolume.h>

#include "BoundaryVoxels.h"
#include "vtkSegmentedRayCastConversions.h"
#include "vtkSegmentedRayCastMapper.h"

using namespace segrc;

namespace
{
constexpr int kSize = 128;

// A 41^3 grid of 1 mm voxels centred on the origin; intensity 100 + 3x; one spherical object
// of radius 10 (label 1).
struct TestScene
{
  Volume image;
  LabelMap labels;
  Scene scene;
};

std::unique_ptr<TestScene> MakeScene(float alpha)
{
  auto t = std::make_unique<TestScene>();
  Grid g;
  g.dims = { 41, 41, 41 };
  g.origin = { -20, -20, -20 };
  auto values = std::make_shared<std::vector<std::int16_t>>(g.VoxelCount());
  auto labels = std::make_shared<std::vector<std::uint16_t>>(g.VoxelCount());
  for (int k = 0; k < 41; ++k)
    for (int j = 0; j < 41; ++j)
      for (int i = 0; i < 41; ++i)
      {
        const glm::dvec3 p = g.WorldFromIndex({ i, j, k });
        (*values)[g.LinearIndex(i, j, k)] = static_cast<std::int16_t>(100 + 3 * p.x);
        (*labels)[g.LinearIndex(i, j, k)] = glm::length(p) <= 10.0 ? 1 : 0;
      }
  t->image = Volume::FromVector(g, values);
  t->labels = LabelMap::FromVector(g, labels);
  t->labels.DiscoverObjects({ { 1, "ball", { 1.0f, 0.2f, 0.2f, alpha } } });
  t->scene = Scene(t->image);
  t->scene.SetLabels(t->labels, ExtractBoundaryVoxels(t->labels));
  return t;
}

struct View
{
  vtkNew<vtkRenderWindow> window;
  vtkNew<vtkRenderer> renderer;
  vtkNew<vtkSegmentedRayCastMapper> mapper;
  vtkNew<vtkVolume> volume;

  explicit View(const Scene& scene)
  {
    window->SetOffScreenRendering(1);
    window->SetMultiSamples(0); // the same picture everywhere
    window->SetSize(kSize, kSize);
    window->AddRenderer(renderer);
    renderer->SetBackground(0, 0, 0);
    mapper->SetScene(&scene);
    DisplayState d;
    d.window = 300;
    d.level = 100;
    d.mode = RenderMode::Deep;
    mapper->SetDisplayState(d);
    volume->SetMapper(mapper);
    renderer->AddVolume(volume);
    vtkCamera* c = renderer->GetActiveCamera();
    c->ParallelProjectionOn();
    c->SetParallelScale(25);
    c->SetPosition(0, 0, 100);
    c->SetFocalPoint(0, 0, 0);
    c->SetViewUp(0, 1, 0);
    c->SetClippingRange(50, 150);
  }

  // RGB of the rendered window, bottom row first.
  std::vector<unsigned char> Pixels()
  {
    window->Render();
    vtkNew<vtkUnsignedCharArray> rgb;
    window->GetPixelData(0, 0, kSize - 1, kSize - 1, 0, rgb);
    return std::vector<unsigned char>(rgb->GetPointer(0), rgb->GetPointer(0) + 3 * kSize * kSize);
  }
};

// The core's frame for the same camera, premultiplied and put over `under` (RGB, 0..1).
glm::dvec3 Expected(const Frame& f, const Scene& scene, int x, int y, const glm::dvec3& under)
{
  const std::size_t p = f.Index(x, y);
  if (f.object[p] < 0)
    return under;
  const glm::vec4 colour = scene.Object(static_cast<std::size_t>(f.object[p])).color;
  const double grey = std::clamp((f.value[p] - (100.0 - 150.0)) / 300.0, 0.0, 1.0);
  // The grey at the 8-bit level the picture tints, in the object's colour at the default tint.
  const glm::dvec3 tinted =
    TintGrey(std::round(grey * 255.0) / 255.0, glm::vec3(colour), kDefaultTint);
  return tinted * static_cast<double>(colour.a) + (1.0 - colour.a) * under;
}

glm::dvec3 At(const std::vector<unsigned char>& rgb, int x, int y)
{
  const std::size_t p = 3 * (static_cast<std::size_t>(y) * kSize + static_cast<std::size_t>(x));
  return glm::dvec3(rgb[p], rgb[p + 1], rgb[p + 2]) / 255.0;
}

void ExpectColor(const glm::dvec3& got, const glm::dvec3& want, double tolerance, int x, int y)
{
  for (int c = 0; c < 3; ++c)
    EXPECT_NEAR(got[c], want[c], tolerance) << "pixel " << x << "," << y << " channel " << c;
}

vtkNew<vtkActor> Quad(double x0, double x1, double z, const glm::dvec3& color)
{
  vtkNew<vtkPlaneSource> plane;
  plane->SetOrigin(x0, -30, z);
  plane->SetPoint1(x1, -30, z);
  plane->SetPoint2(x0, 30, z);
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputConnection(plane->GetOutputPort());
  vtkNew<vtkActor> actor;
  actor->SetMapper(mapper);
  actor->GetProperty()->SetColor(color.r, color.g, color.b);
  actor->GetProperty()->LightingOff(); // flat colour: the test compares exact pixels
  return actor;
}
// The grey image's slice k = 20 (z = 0), at full opacity, as Slicer shows slices in 3-D.
vtkSmartPointer<vtkImageActor> Slice(const Volume& image)
{
  vtkNew<vtkImageData> slice;
  slice->SetDimensions(41, 41, 1);
  slice->SetOrigin(-20, -20, 0);
  vtkNew<vtkShortArray> scalars;
  scalars->SetNumberOfTuples(41 * 41);
  for (int j = 0; j < 41; ++j)
    for (int i = 0; i < 41; ++i)
      scalars->SetValue(j * 41 + i, static_cast<short>(image.Value(i, j, 20)));
  slice->GetPointData()->SetScalars(scalars);
  auto actor = vtkSmartPointer<vtkImageActor>::New();
  actor->GetMapper()->SetInputData(slice);
  actor->GetProperty()->SetColorWindow(300);
  actor->GetProperty()->SetColorLevel(100);
  actor->GetProperty()->SetInterpolationTypeToNearest();
  return actor;
}

// A perspective view with a surface in front of part of the ball, a surface behind it and the
// image slice through it.
void AddComposition(View& view, const Volume& image)
{
  vtkCamera* camera = view.renderer->GetActiveCamera();
  camera->ParallelProjectionOff();
  camera->SetPosition(40, 30, 90);
  camera->SetViewAngle(30);
  camera->SetClippingRange(40, 160);
  view.renderer->AddActor(Quad(-30, 0, 5, { 0.2, 0.6, 0.2 }));
  view.renderer->AddActor(Quad(0, 30, -15, { 0.2, 0.3, 0.8 }));
  view.renderer->AddActor(Slice(image));
}

// What the window holds when the mapper draws: the geometry alone (RGB, bottom row first) and
// its depth as view depth.
struct Geometry
{
  std::vector<unsigned char> rgb;
  std::vector<float> viewDepth;
};

Geometry DrawGeometryAlone(View& view, const Camera& camera)
{
  view.volume->VisibilityOff();
  Geometry g;
  g.rgb = view.Pixels();
  std::vector<float> zbuffer(static_cast<std::size_t>(kSize * kSize));
  EXPECT_TRUE(view.window->GetZbufferData(0, 0, kSize - 1, kSize - 1, zbuffer.data()));
  ViewDepthFromZBuffer(camera, zbuffer.data(), zbuffer.size(), g.viewDepth);
  view.volume->VisibilityOn();
  return g;
}

// The largest difference (in levels of 255) between the window's RGB and the premultiplied
// frame `over` put over `under` with "src + (1 - src.a) dst", and the pixel where it is.
std::pair<int, std::size_t> WorstDifferenceFromOver(const std::vector<unsigned char>& rgb,
                                                    const std::vector<std::uint8_t>& over,
                                                    const std::vector<unsigned char>& under)
{
  std::pair<int, std::size_t> worst{ 0, 0 };
  for (std::size_t p = 0; p < static_cast<std::size_t>(kSize * kSize); ++p)
  {
    const int a = over[4 * p + 3];
    for (std::size_t c = 0; c < 3; ++c)
    {
      const int want = std::min(255, over[4 * p + c] + (under[3 * p + c] * (255 - a) + 127) / 255);
      const int error = std::abs(int(rgb[3 * p + c]) - want);
      if (error > worst.first)
        worst = { error, p };
    }
  }
  return worst;
}
} // namespace

TEST(SegmentedRayCastMapper, DrawsTheCoreFrameInAVtkWindow)
{
  auto t = MakeScene(1.0f);
  View view(t->scene);
  const std::vector<unsigned char> rgb = view.Pixels();
  const Frame f = Render(t->scene,
                         [&]
                         {
                           RenderSettings s;
                           s.display = view.mapper->GetDisplayState();
                           s.camera = CameraFromRenderer(view.renderer);
                           return s;
                         }());
  std::size_t inside = 0;
  for (int y = 0; y < kSize; y += 3)
    for (int x = 0; x < kSize; x += 3)
    {
      ExpectColor(At(rgb, x, y), Expected(f, t->scene, x, y, glm::dvec3(0.0)), 1.5 / 255.0, x, y);
      inside += f.object[f.Index(x, y)] >= 0 ? 1 : 0;
    }
  EXPECT_GT(inside, 100u);
  // The delegate's own frame is the core's.
  EXPECT_EQ(view.mapper->GetLastFrame().object, f.object);
}

// Every pixel, drawn or not, is the core's frame put over what the window held: a coloured
// background behind a half-transparent object shows any error in the "over" (premultiplied, in
// the window's own blending) or in which rectangle of pixels is blended.
TEST(SegmentedRayCastMapper, BlendsTheFrameOverTheWindowPixelForPixel)
{
  auto t = MakeScene(0.5f);
  View view(t->scene);
  const glm::dvec3 background(0.6, 0.3, 0.15);
  view.renderer->SetBackground(background.r, background.g, background.b);
  const std::vector<unsigned char> rgb = view.Pixels();
  RenderSettings s;
  s.display = view.mapper->GetDisplayState();
  s.camera = CameraFromRenderer(view.renderer);
  const Frame f = Render(t->scene, s);
  std::size_t drawn = 0;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x)
    {
      ExpectColor(At(rgb, x, y), Expected(f, t->scene, x, y, background), 1.5 / 255.0, x, y);
      drawn += f.object[f.Index(x, y)] >= 0 ? 1 : 0;
    }
  EXPECT_GT(drawn, 100u);
}

// In the right half of a window split in two (as Slicer's and ParaView's layouts split theirs),
// with the ball off the viewport's centre: the right half is the core's frame over the
// background pixel for pixel, and the mapper draws nothing in the left half.
TEST(SegmentedRayCastMapper, DrawsOnlyItsOwnPixelsInASplitWindow)
{
  auto t = MakeScene(0.5f);
  View view(t->scene);
  view.window->SetSize(2 * kSize, kSize);
  view.renderer->SetViewport(0.5, 0.0, 1.0, 1.0);
  const glm::dvec3 background(0.6, 0.3, 0.15);
  view.renderer->SetBackground(background.r, background.g, background.b);
  const glm::dvec3 green(0.1, 0.7, 0.2);
  vtkNew<vtkRenderer> left;
  left->SetViewport(0.0, 0.0, 0.5, 1.0);
  left->SetBackground(green.r, green.g, green.b);
  view.window->AddRenderer(left);
  vtkCamera* camera = view.renderer->GetActiveCamera();
  camera->SetPosition(9, -6, 100);
  camera->SetFocalPoint(9, -6, 0);
  view.window->Render();
  vtkNew<vtkUnsignedCharArray> pixels;
  view.window->GetPixelData(0, 0, 2 * kSize - 1, kSize - 1, 0, pixels);
  auto at = [&](int x, int y)
  {
    const unsigned char* p = pixels->GetPointer(3 * (static_cast<vtkIdType>(y) * 2 * kSize + x));
    return glm::dvec3(p[0], p[1], p[2]) / 255.0;
  };
  RenderSettings s;
  s.display = view.mapper->GetDisplayState();
  s.camera = CameraFromRenderer(view.renderer);
  ASSERT_EQ(s.camera.width, kSize);
  const Frame f = Render(t->scene, s);
  std::size_t drawn = 0;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x)
    {
      ExpectColor(at(x, y), green, 1.0 / 255.0, x, y);
      ExpectColor(
        at(kSize + x, y), Expected(f, t->scene, x, y, background), 1.5 / 255.0, kSize + x, y);
      drawn += f.object[f.Index(x, y)] >= 0 ? 1 : 0;
    }
  EXPECT_GT(drawn, 100u);
  EXPECT_LT(f.object[f.Index(kSize / 2 + 30, kSize / 2 + 30)], 0); // the ball is off-centre
}

TEST(SegmentedRayCastMapper, ComposesByDepthWithSurfaces)
{
  for (const float alpha : { 1.0f, 0.5f })
  {
    auto t = MakeScene(alpha);
    View view(t->scene);
    const glm::dvec3 green(0, 1, 0);
    const glm::dvec3 blue(0, 0, 1);
    view.renderer->AddActor(Quad(-30, 0, 20, green)); // in front of the ball, on the left
    view.renderer->AddActor(Quad(0, 30, -20, blue));  // behind it, on the right
    const std::vector<unsigned char> rgb = view.Pixels();
    RenderSettings s;
    s.display = view.mapper->GetDisplayState();
    s.camera = CameraFromRenderer(view.renderer);
    const Frame f = Render(t->scene, s); // nothing of the ball is behind the blue quad
    const int mid = kSize / 2;
    // Left of centre: the green quad hides the ball.
    ExpectColor(At(rgb, mid - 10, mid), green, 1.5 / 255.0, mid - 10, mid);
    // Right of centre, on the ball: the ball over blue; partly opaque lets blue show through.
    ASSERT_GE(f.object[f.Index(mid + 10, mid)], 0);
    ExpectColor(At(rgb, mid + 10, mid),
                Expected(f, t->scene, mid + 10, mid, blue),
                2.0 / 255.0,
                mid + 10,
                mid);
    if (alpha < 1.0f)
      EXPECT_GT(At(rgb, mid + 10, mid).b, 0.45);
    // Right, off the ball: blue.
    ExpectColor(At(rgb, kSize - 5, mid), blue, 1.5 / 255.0, kSize - 5, mid);
  }
}

TEST(SegmentedRayCastMapper, ComposesWithAnImageSliceAtFullOpacity)
{
  auto t = MakeScene(1.0f);
  View view(t->scene);
  // The grey image's slice k = 20 (z = 0): it cuts the ball in half.
  view.renderer->AddActor(Slice(t->image));
  const std::vector<unsigned char> rgb = view.Pixels();
  // Expected: the ball only in front of z = 0 (view depth 100), over the slice.
  RenderSettings s;
  s.display = view.mapper->GetDisplayState();
  s.camera = CameraFromRenderer(view.renderer);
  const std::vector<float> sliceDepth(static_cast<std::size_t>(kSize * kSize), 100.0f);
  s.opaqueDepth = &sliceDepth;
  const Frame f = Render(t->scene, s);
  const Frame whole = Render(t->scene,
                             [&]
                             {
                               RenderSettings w = s;
                               w.opaqueDepth = nullptr;
                               return w;
                             }());
  const int mid = kSize / 2;
  for (const int x : { mid - 12, mid, mid + 12 })
  {
    ASSERT_GE(f.object[f.Index(x, mid)], 0);
    ExpectColor(
      At(rgb, x, mid), Expected(f, t->scene, x, mid, glm::dvec3(0.0)), 2.0 / 255.0, x, mid);
  }
  // The cut is real: the right half's MIP (values grow with x) now stops at the slice... and the
  // left half differs from the uncut ball wherever the ball's back half held the maximum.
  const glm::dvec3 edge = At(rgb, mid + 36, mid); // the slice itself (x = 14 mm), off the ball
  EXPECT_GT(edge.r, 0.3);
  EXPECT_NEAR(edge.r, edge.g, 1.5 / 255.0); // grey
  EXPECT_EQ(f.object, whole.object);
}

TEST(SegmentedRayCastMapper, PicksFromTheIdBuffer)
{
  auto t = MakeScene(1.0f);
  View view(t->scene);
  view.Pixels();
  const PickResult centre = view.mapper->PickDisplay(kSize / 2, kSize / 2);
  ASSERT_TRUE(centre.hit);
  EXPECT_EQ(centre.object, 0);
  EXPECT_NEAR(centre.world.z, 10.0 + t->scene.VoxelSphereRadius(), 1.0); // the ball's front
  EXPECT_FALSE(view.mapper->PickDisplay(2, 2).hit);
  // The bounds are the image block's.
  double b[6];
  view.mapper->GetBounds(b);
  EXPECT_DOUBLE_EQ(b[0], -20.0);
  EXPECT_DOUBLE_EQ(b[5], 20.0);
}

TEST(SegmentedRayCastMapper, ComposesAPerspectiveSceneAsTheCoreFrameSays)
{
  // A partly opaque ball (alpha 0.7) among geometry (AddComposition). The window must be the
  // core's frame, made with the geometry's depth, put "over" what the geometry alone drew. Held
  // to the core rather than to a stored picture, the test passes on any OpenGL that draws the
  // same geometry the same way twice, and fails on any error of the mapper's camera, depth
  // read-back or blend.
  auto t = MakeScene(0.7f);
  View view(t->scene);
  AddComposition(view, t->image);
  RenderSettings s;
  s.display = view.mapper->GetDisplayState();
  s.camera = CameraFromRenderer(view.renderer);
  const Geometry geometry = DrawGeometryAlone(view, s.camera);
  const std::vector<unsigned char> rgb = view.Pixels();
  s.opaqueDepth = &geometry.viewDepth;
  const Frame f = Render(t->scene, s);
  // One level of 255: the window's blend rounds once, in its own arithmetic, where the test
  // rounds in integers (the consumer test of the installed mapper allows the same).
  constexpr int kTolerance = 1;
  const auto [worst, at] = WorstDifferenceFromOver(
    rgb, ToRgba8(f, t->scene, s.display.window, s.display.level), geometry.rgb);
  EXPECT_LE(worst, kTolerance) << "at pixel " << at % kSize << "," << at / kSize;
  // The case is the one meant: the ball is drawn, and the geometry hides part of it.
  RenderSettings whole = s;
  whole.opaqueDepth = nullptr;
  const Frame uncut = Render(t->scene, whole);
  std::size_t drawn = 0;
  std::size_t hidden = 0;
  for (std::size_t p = 0; p < f.object.size(); ++p)
  {
    drawn += f.object[p] >= 0 ? 1 : 0;
    hidden += f.object[p] < 0 && uncut.object[p] >= 0 ? 1 : 0;
  }
  EXPECT_GT(drawn, 500u);
  EXPECT_GT(hidden, 50u);
  EXPECT_NE(f.value, uncut.value);
  // The mapper's own frame is the core's.
  EXPECT_EQ(view.mapper->GetLastFrame().object, f.object);
  EXPECT_EQ(view.mapper->GetLastFrame().value, f.value);
}
