#pragma once
/// @file Phantom.h
/// @brief The built-in phantom: a deterministic MRA-like scene that shows what the method is for.

#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "LabelMap.h"
#include "VesselTree.h"
#include "Volume.h"
#include "segrc_core_export.h"

namespace segrc
{

/// Where the phantom's structures sit, in world mm (LPS, the volume centred on the origin).
/// Tests and docs/Design.md use these to find each structure without reading pixels.
struct PhantomLayout
{
  glm::dvec3 fieldOfView{ 204.8, 204.8, 100.0 };

  // Label 1, "organ": parenchyma with brighter vessels inside it; the missed vessel runs beside it.
  glm::dvec3 organCentre{ -45.0, 20.0, 0.0 };
  glm::dvec3 organSemiAxes{ 35.0, 28.0, 25.0 };
  // Label 2, "kidney": the segmentation leaves out the hilum, a notch on its medial (-x) side
  // that holds sinus fat and the renal vessels.
  glm::dvec3 kidneyCentre{ 48.0, 30.0, 0.0 };
  glm::dvec3 kidneySemiAxes{ 18.0, 30.0, 22.0 };
  glm::dvec3 hilumCentre{ 31.0, 30.0, 0.0 };
  double hilumRadius = 9.0;
  // Label 3, "tumour": a sphere with a tail one voxel thick, along +x from the sphere's surface.
  glm::dvec3 tumourCentre{ 0.0, -50.0, 10.0 };
  double tumourRadius = 12.0;
  double tailLength = 25.0;
  // A vessel that is in the image but in neither the label map nor the tubes, this far (mm) from
  // the organ's surface (gap between the organ and the vessel wall).
  double missedVesselGap = 2.0;
  double missedVesselRadius = 1.5;

  // Intensities, in the units of the image (int16), as in time-of-flight MRA.
  double background = 60.0;
  double parenchyma = 250.0;
  double kidneyCortex = 320.0;
  double sinusFat = 120.0;
  double tumour = 400.0;
  double organVessel = 520.0;
  double vessel = 700.0;
  double noiseSigma = 15.0;
};

/// One structure of the phantom and what it lets a user check.
struct PhantomFeature
{
  std::string name;
  std::string shows;
};

/// The phantom: image, label map (objects named and coloured) and the vessel tree.
struct Phantom
{
  Volume image;
  LabelMap labels;
  VesselTree tubes;
  PhantomLayout layout;
  std::vector<PhantomFeature> features;
};

/// Builds the phantom on a dims grid covering layout.fieldOfView; identical for a given `dims`
/// and `seed` on any thread count. 256x256x100 is the default and 512x512x108 the large size.
SEGRC_CORE_EXPORT Phantom MakePhantom(const glm::ivec3& dims = { 256, 256, 100 },
                                      unsigned seed = 2002,
                                      const PhantomLayout& layout = {});

/// The tube ids of the phantom's vessel tree, for tests and documentation.
namespace PhantomTube
{
constexpr int Trunk = 1;
constexpr int LeftBranch = 2;
constexpr int RightBranch = 3;
constexpr int Tortuous = 4;  ///< a helical branch of RightBranch
constexpr int LeftUpper = 5; ///< children of LeftBranch
constexpr int LeftLower = 6;
constexpr int Renal = 7; ///< enters the kidney's hilum; child of RightBranch
} // namespace PhantomTube

} // namespace segrc
