#pragma once
/// @file vtkSegmentedRayCastStudyReader.h

#include <memory>
#include <string>

#include "SegmentedRayCastParaViewModule.h" // for the export macro
#include <vtkImageAlgorithm.h>

namespace segrc
{
struct Slab;
}

class vtkPolyData;

/**
 * @class vtkSegmentedRayCastStudyReader
 * @brief Reads a SegmentedRayCast study through the project's logic (every image, label map,
 * label description and tube format it reads, with its checks) as pieces of slices.
 *
 * Output 0 is image data in world coordinates (LPS mm: origin, spacing and direction as in the
 * file) with point arrays "Image" (the grey values, their own type), "Labels" (unsigned short,
 * when a label map is given) and "vtkGhostType". A piece request (ParaView's rank of N) gets
 * its slab of slices (segrc::Slab::Split) plus one ghost slice each side, marked as duplicate
 * points; the field data "SegmentedRayCastSlab" holds the owned slices, the piece's slices and
 * the whole slice count, and "LabelValues", "LabelNames" and "LabelColors" list the label
 * objects of the piece's slices. Output 1 is the vessel tree as polylines, one per tube, with
 * point data "Radius" and cell data "TubeId" and "ParentId": on one piece the whole tree, on a
 * piece of several every tube but with points only for the tubes that reach its slices
 * (TubeReach; the field "SegmentedRayCastTubeReach" on output 0 says at what factor). Ranks
 * draw the points that lie in their own slices but must agree on the tree's structure.
 *
 * Each piece request reads its slices and ghosts alone (segrc::LoadStudySlices: an uncompressed
 * MetaImage only those slices' bytes; other formats whole, then cut), kept until a file name or
 * the piece changes; the label objects are those its slices hold (the representation makes the
 * ranks agree on all of them). A bad file is reported through vtkErrorMacro with the logic's
 * message, which names the file and the problem, and the outputs are left empty.
 */
class SEGMENTEDRAYCASTPARAVIEW_EXPORT vtkSegmentedRayCastStudyReader : public vtkImageAlgorithm
{
public:
  static vtkSegmentedRayCastStudyReader* New();
  vtkTypeMacro(vtkSegmentedRayCastStudyReader, vtkImageAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// The grey image (required) or a study file (.segrc: segrc::ReadStudyFile, which names them
  /// all), the label map, the ITK-SNAP label descriptions and the tubes (.tre, .vtp, .vtk,
  /// .mrk.json): the files segrc_render's options name. Those given override a study file's.
  vtkSetStringMacro(FileName);
  vtkGetStringMacro(FileName);
  vtkSetStringMacro(LabelFileName);
  vtkGetStringMacro(LabelFileName);
  vtkSetStringMacro(LabelNamesFileName);
  vtkGetStringMacro(LabelNamesFileName);
  vtkSetStringMacro(TubeFileName);
  vtkGetStringMacro(TubeFileName);
  ///@}

  ///@{
  /// Whether a study file may name files outside its own folder (absolute paths, or paths
  /// through ".."); off by default, since a study file is a document others send.
  vtkSetMacro(AllowOutsidePaths, bool);
  vtkGetMacro(AllowOutsidePaths, bool);
  vtkBooleanMacro(AllowOutsidePaths, bool);
  ///@}

  ///@{
  /// In a piece of several, the tubes kept: those with a point whose sphere at TubeReach times
  /// its radius reaches the piece's slices (segrc::TubesOfPiece), all their points; the others
  /// keep their ids and parents and no points. Default 4, the top of the factor slider: gated
  /// deep rays need it at least as large as the tube factor, and raising it reads the tubes
  /// again. One piece always has the whole tree.
  vtkSetClampMacro(TubeReach, double, 0.0, 100.0);
  vtkGetMacro(TubeReach, double);
  ///@}

  /// The tubes' output (port 1).
  vtkPolyData* GetTubesOutput();

protected:
  vtkSegmentedRayCastStudyReader();
  ~vtkSegmentedRayCastStudyReader() override;
  int FillOutputPortInformation(int port, vtkInformation* info) override;
  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

private:
  vtkSegmentedRayCastStudyReader(const vtkSegmentedRayCastStudyReader&) = delete;
  void operator=(const vtkSegmentedRayCastStudyReader&) = delete;
  bool Load();
  bool LoadSlices(const segrc::Slab& slab, bool whole);

  char* FileName = nullptr;
  char* LabelFileName = nullptr;
  char* LabelNamesFileName = nullptr;
  char* TubeFileName = nullptr;
  bool AllowOutsidePaths = false;
  double TubeReach = 4.0;
  struct Loaded;
  std::unique_ptr<Loaded> Study;
};
