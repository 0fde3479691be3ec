#pragma once
/// @file Scene.h
/// @brief What the renderer draws: the image, its segmented objects and their display state.

#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "BoundaryVoxels.h"
#include "Bounds.h"
#include "BrickExtremes.h"
#include "DisplayState.h"
#include "Geometry.h"
#include "LabelMap.h"
#include "VesselTree.h"
#include "Volume.h"
#include "segrc_core_export.h"

namespace segrc
{

enum class ObjectKind
{
  Label, ///< a label map object, seen as the spheres of its boundary voxels
  Tube   ///< one vessel tube, seen as the spheres of its centreline points
};

/// One object of the scene and its display state.
struct SceneObject
{
  ObjectKind kind = ObjectKind::Label;
  std::uint16_t label = 0; ///< for Label objects
  int tubeId = -1;         ///< for Tube objects
  std::string name;
  glm::vec4 color{ 1.0f };
  bool visible = true;
  // How the object is drawn (its own margin, factor, transfer function) is display state, not
  // scene: see DisplayState::objects.
};

/// The k-th of the 26 voxel offsets of a neighbourhood (k in 0..25), as BoundaryNeighbours numbers
/// them.
SEGRC_CORE_EXPORT glm::ivec3 NeighbourOffset(int k);

/// Per boundary voxel (in `boundary.indices` order), a 26-bit mask of its neighbours that are
/// boundary voxels of the same object (bit k: the voxel at NeighbourOffset(k)). Found once per
/// label map by binary search in each object's ascending indices; margin-independent. 4 bytes per
/// boundary voxel.
SEGRC_CORE_EXPORT std::vector<std::uint32_t> BoundaryNeighbours(const Grid& grid,
                                                                const BoundaryVoxels& boundary);

/// Where label objects touch: per boundary voxel (in `boundary.indices` order), a 26-bit mask of
/// its neighbours that are boundary voxels of another object, and per object (in
/// `boundary.objects` order) the other objects whose boundary voxels neighbour its own, in
/// ascending order. Found once per label map; margin-independent. 4 bytes per boundary voxel.
struct SEGRC_CORE_EXPORT TouchingObjects
{
  std::vector<std::uint32_t> masks;
  std::vector<std::vector<std::uint32_t>> touching;
  /// The search's work: neighbour voxels looked up plus owners read (for tests of how it scales
  /// with overlapping layers).
  std::size_t work = 0;
};
SEGRC_CORE_EXPORT TouchingObjects BoundaryNeighboursOfOtherObjects(const Grid& grid,
                                                                   const BoundaryVoxels& boundary);

/// @brief The image plus its objects: label objects first (in label order), then one object per
/// tube (in the tree's order). Object indices are stable for the life of the scene; they are
/// what the id buffer holds.
///
/// The scene keeps the boundary voxels it is given (4 bytes each) and a copy of the vessel
/// tree (whose visibility it uses), and refers to the image and the label map's grid, which must
/// outlive it. Nothing here depends on the camera: dilation and visibility are read each frame.
class SEGRC_CORE_EXPORT Scene
{
public:
  Scene() = default;
  explicit Scene(Volume image);

  /// Adds the objects of a label map, with the boundary voxels extracted from it.
  void SetLabels(const LabelMap& labels, BoundaryVoxels boundary);
  /// The same for objects from several label layers on one grid (a layered segmentation):
  /// `objects` and `boundary.objects` in the same order.
  void SetLabels(const Grid& grid,
                 const std::vector<LabelObject>& objects,
                 BoundaryVoxels boundary);
  /// Adds one object per tube of `tree`.
  void SetTubes(VesselTree tree);
  /// The label maps the label objects came from (shared, not copied): what gated deep rays read
  /// to tell an object's own voxels. SetLabels(labels, ...) sets it to `labels`; a layered
  /// segmentation passes its layers here after SetLabels(grid, ...).
  void SetLabelLayers(std::vector<LabelMap> layers);
  const std::vector<LabelMap>& LabelLayers() const { return layers_; }
  /// A number that changes whenever the objects do (a new scene, SetLabels, SetTubes): what
  /// caches of per-object data (FrameRenderer's gates) check.
  std::uint64_t Serial() const { return serial_; }

  const Volume& Image() const { return image_; }
  /// The image's intensity range, found once when the scene is made.
  Volume::Range ImageRange() const { return imageRange_; }
  /// Bounds on the image's samples per brick, found once when the scene is made (1/64 byte per
  /// voxel): what lets MIP and MinIP rays step over what cannot change them.
  const BrickExtremes& Bricks() const { return bricks_; }
  const std::vector<SceneObject>& Objects() const { return objects_; }
  SceneObject& Object(std::size_t index) { return objects_.at(index); }
  const SceneObject& Object(std::size_t index) const { return objects_.at(index); }
  /// Index of the object of a label value or a tube id; -1 when there is none.
  int FindLabelObject(std::uint16_t label) const;
  int FindTubeObject(int tubeId) const;

  VesselTree& Tubes() { return tree_; }
  const VesselTree& Tubes() const { return tree_; }
  const BoundaryVoxels& Boundary() const { return boundary_; }

  /// Radius of a boundary voxel's sphere before dilation: half the voxel's diagonal.
  double VoxelSphereRadius() const { return labelGrid_.HalfVoxelDiagonal(); }
  /// The grid of the label objects' boundary voxels (the image's).
  const Grid& LabelGrid() const { return labelGrid_; }

  /// True when the object would draw: visible, and for a tube also visible in the tree.
  bool IsDrawn(std::size_t object) const;

  /// The spheres of every drawn object with radii dilated: a label's radius grows by its margin
  /// in mm, a tube's is multiplied by its factor (each the object's own or the frame's, from
  /// `display`). Spheres of radius <= 0 are left out. `spheres` is cleared first and keeps its
  /// capacity, so a renderer can reuse it from frame to frame.
  void GatherSpheres(const DisplayState& display, std::vector<Sphere>& spheres) const;

  /// The box of what would be drawn: the spheres of the drawn objects as GatherSpheres makes
  /// them (dilation included), or of one object only (`object` >= 0, drawn or not). Empty when
  /// there are none.
  Bounds DrawnBounds(const DisplayState& display, int object = -1) const;

  /// The world centre and undilated radius of an object's point (as Sphere::point names it).
  Sphere PointSphere(std::uint32_t object, std::uint32_t point) const;

private:
  Volume image_;
  Volume::Range imageRange_;
  BrickExtremes bricks_;
  Grid labelGrid_;
  BoundaryVoxels boundary_;
  std::vector<std::uint32_t> neighbours_; // BoundaryNeighbours(labelGrid_, boundary_)
  TouchingObjects touching_;              // BoundaryNeighboursOfOtherObjects(labelGrid_, boundary_)
  VesselTree tree_;
  std::vector<SceneObject> objects_;
  std::vector<LabelMap> layers_;
  std::uint64_t serial_ = 0;
  void Touch();
  // GatherSpheres' tube part, appended to `spheres`.
  void AppendTubeSpheres(const DisplayState& display, std::vector<Sphere>& spheres) const;
};

} // namespace segrc
