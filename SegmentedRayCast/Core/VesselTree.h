#pragma once
/// @file VesselTree.h
/// @brief Vessel tubes (centreline points with radii) linked into trees.

#include <cstddef>
#include <string>
#include <unordered_map>
#include <vector>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "segrc_core_export.h"

namespace segrc
{

/// A medial-axis point of a tube: world position (mm, LPS) and radius (mm).
struct TubePoint
{
  glm::dvec3 positionInWorld{ 0.0 };
  double radiusInMm = 0.0;
};

/// One tube. parentId is -1 for a root; parentPoint is the index of the parent's point where this
/// tube attaches, or -1 when the file did not say.
struct Tube
{
  int id = -1;
  std::string name;
  int parentId = -1;
  int parentPoint = -1;
  glm::vec4 color{ 1.0f, 0.0f, 0.0f, 1.0f };
  std::vector<TubePoint> points;
};

/// The largest |coordinate| and radius a tube point may have, in mm.
constexpr double kMaxTubeCoordinateMm = 1e6;

/// How strictly VesselTree::Build checks its tubes.
struct TreeValidation
{
  /// Reject radii that are zero, negative or not finite. Only format tests turn this off.
  bool requirePositiveRadii = true;
  /// A rank's part of a tree (TubesOfPiece): tubes may have no points, another rank holding
  /// them, and a tube attached to such a parent is not checked against its points.
  bool partial = false;
};

/// @brief A forest of tubes with parent/child queries and visibility.
///
/// Built once and validated: ids are unique, every parentId names a tube, parent links form no
/// cycle, radii are positive (unless told otherwise) and parentPoint is within the parent. Tubes
/// keep the order they were given in; Children() and Subtree() list tubes in that order.
///
/// Visibility is per tube. A subtree is shown or hidden by setting every tube in it, so hiding a
/// subtree and then showing one of its branches shows just that branch, as a user would expect.
class SEGRC_CORE_EXPORT VesselTree
{
public:
  VesselTree() = default;
  /// Validates `tubes`; throws segrc::Error starting with `source` (a file name) when they are bad.
  static VesselTree Build(std::vector<Tube> tubes,
                          const std::string& source,
                          const TreeValidation& validation = {});

  const std::vector<Tube>& Tubes() const { return tubes_; }
  bool Empty() const { return tubes_.empty(); }
  const Tube* FindTube(int id) const;
  std::size_t PointCount() const;

  std::vector<int> Roots() const;
  const std::vector<int>& Children(int id) const;
  /// The tube `id` and all its descendants, parents before children.
  std::vector<int> Subtree(int id) const;
  /// The root above `id` (itself when it is a root).
  int RootOf(int id) const;

  void SetTubeColor(int id, const glm::vec4& color);

  void SetTubeVisible(int id, bool visible);
  bool IsTubeVisible(int id) const;
  void SetSubtreeVisible(int id, bool visible);
  /// True when every tube of the subtree is visible.
  bool IsSubtreeVisible(int id) const;
  void ShowAll();

private:
  std::size_t IndexOf(int id) const;

  std::vector<Tube> tubes_;
  std::vector<std::vector<int>> children_; // by tube index
  std::vector<char> visible_;              // by tube index
  std::unordered_map<int, std::size_t> indexOfId_;
};

/// The i-th colour of a palette of distinct, light colours (hues a golden angle apart, so any
/// run of neighbours differs), for telling trees apart on a dark background.
SEGRC_CORE_EXPORT glm::vec4 DistinctColor(std::size_t i);

/// When every tube has the same colour (the file gave none, or one for all), gives each tree
/// (a root and its subtree) its own DistinctColor, in the order of the roots; returns whether it
/// did. Trees the file coloured differently keep their colours.
SEGRC_CORE_EXPORT bool ColorTreesDistinctly(VesselTree& tree);

} // namespace segrc
