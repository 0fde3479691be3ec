#pragma once
/// @file vtkSegmentedRayCastPieces.h
/// @brief A rank's piece of a study, from what vtkSegmentedRayCastStudyReader produced, and
/// the all-reductions of segrc::PieceRenderer over a vtkMultiProcessController (MPI under
/// mpirun and pvserver). Not wrapped: the core's types are not VTK's.

#include <limits>

#include <segrc/PieceRendering.h>
#include <segrc/Scene.h>

#include "SegmentedRayCastParaViewModule.h" // for the export macro

class vtkFieldData;
class vtkImageData;
class vtkMultiProcessController;
class vtkPolyData;

namespace segrc::pv
{

/// A rank's scene and its slab.
struct Piece
{
  Slab slab;
  Scene scene;
  /// The factor at which the reader kept the tubes that reach this piece (TubeReach), +infinity
  /// when it holds the whole tree: a gated frame's tube factor must not exceed it.
  double tubeReach = std::numeric_limits<double>::infinity();
};

/// The piece in the reader's outputs: the image and label arrays are shared, not copied (the
/// scene keeps the arrays alive); the objects come from the field data and the tree from the
/// polylines, or (tubes nullptr) from the image's field data. Throws segrc::Error when the data
/// are not a study reader's piece.
SEGMENTEDRAYCASTPARAVIEW_EXPORT Piece
PieceFromReader(vtkImageData* image,
                vtkPolyData* tubes,
                const std::vector<LabelObject>* objects = nullptr);

/// The label objects the reader found in this rank's slices (its field data), or none.
SEGMENTEDRAYCASTPARAVIEW_EXPORT std::vector<LabelObject> ObjectsFromReader(vtkImageData* image);

/// What the ranks agree on before they split a study: the label objects of all their slices
/// (sorted by label; the same list, so the same object indices, on every rank), and whether every
/// rank has its piece (`mine` false for a rank that could not read one). Collective: every rank
/// calls it, pieces or not. One rank alone gets its own list back.
struct Agreement
{
  std::vector<LabelObject> objects;
  bool everyRankHasItsPiece = true;
};
SEGMENTEDRAYCASTPARAVIEW_EXPORT Agreement Agree(const std::vector<LabelObject>& local,
                                                bool mine,
                                                vtkMultiProcessController* controller);

/// The vessel tree as field arrays "TubePoints" (x, y, z, radius per point), "TubeTable" (id,
/// parent id, parent point, point count per tube) and "TubeColors" (RGBA per tube), and back.
SEGMENTEDRAYCASTPARAVIEW_EXPORT void AddTreeFields(const VesselTree& tree, vtkFieldData* fields);
SEGMENTEDRAYCASTPARAVIEW_EXPORT VesselTree TreeFromFields(vtkFieldData* fields);

/// segrc::PixelExchange over a controller's AllReduce (MIN_OP, MAX_OP) and AllGather (alpha
/// compositing's runs): one collective per call, so every rank must render the same frames in
/// the same order.
class SEGMENTEDRAYCASTPARAVIEW_EXPORT ControllerExchange : public PixelExchange
{
public:
  explicit ControllerExchange(vtkMultiProcessController* controller);
  void AllMin(std::vector<double>& values) override;
  void AllMax(std::vector<double>& values) override;
  void AllMin(std::vector<float>& values) override;
  void AllMax(std::vector<float>& values) override;
  void AllMin(std::vector<std::uint64_t>& values) override;
  void AllGather(const std::vector<float>& mine, std::vector<float>& all) override;
  int Rank() const override;
  int Ranks() const override;
  /// Bytes reduced or gathered so far (what each rank sent).
  std::size_t BytesReduced() const { return bytes_; }

private:
  vtkMultiProcessController* controller_;
  std::size_t bytes_ = 0;
};

} // namespace segrc::pv
