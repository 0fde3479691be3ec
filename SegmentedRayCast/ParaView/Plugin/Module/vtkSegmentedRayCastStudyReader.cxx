#include "vtkSegmentedRayCastStudyReader.h"

#include <limits>
#include <string>

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDataSetAttributes.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkIntArray.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkShortArray.h>
#include <vtkStreamingDemandDrivenPipeline.h>
#include <vtkStringArray.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnsignedShortArray.h>

#include <segrc/Error.h>
#include <segrc/ImageIO.h>
#include <segrc/PieceRendering.h>
#include <segrc/Study.h>
#include <segrc/StudyOptions.h>

#include "vtkSegmentedRayCastPieces.h"

vtkStandardNewMacro(vtkSegmentedRayCastStudyReader);

// The files, the image's whole grid (from its header), and the slices last read.
struct vtkSegmentedRayCastStudyReader::Loaded
{
  segrc::StudyFiles files;
  segrc::Grid grid;
  int begin = -1;
  int end = -1;
  double reach = -1.0; ///< the factor study.tubes was cut at (+infinity: the whole tree)
  segrc::Study study;
};

namespace
{
bool SameFiles(const segrc::StudyFiles& a, const segrc::StudyFiles& b)
{
  return a.image == b.image && a.labels == b.labels && a.labelDescriptions == b.labelDescriptions &&
         a.tubes == b.tubes && a.thresholdImage == b.thresholdImage &&
         a.threshold.has_value() == b.threshold.has_value();
}
} // namespace

vtkSegmentedRayCastStudyReader::vtkSegmentedRayCastStudyReader()
{
  this->SetNumberOfInputPorts(0);
  this->SetNumberOfOutputPorts(2);
}

vtkSegmentedRayCastStudyReader::~vtkSegmentedRayCastStudyReader()
{
  this->SetFileName(nullptr);
  this->SetLabelFileName(nullptr);
  this->SetLabelNamesFileName(nullptr);
  this->SetTubeFileName(nullptr);
}

void vtkSegmentedRayCastStudyReader::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << (this->FileName ? this->FileName : "(none)") << "\n";
  os << indent << "LabelFileName: " << (this->LabelFileName ? this->LabelFileName : "(none)")
     << "\n";
  os << indent
     << "LabelNamesFileName: " << (this->LabelNamesFileName ? this->LabelNamesFileName : "(none)")
     << "\n";
  os << indent << "TubeFileName: " << (this->TubeFileName ? this->TubeFileName : "(none)") << "\n";
  os << indent << "AllowOutsidePaths: " << (this->AllowOutsidePaths ? "on" : "off") << "\n";
  os << indent << "TubeReach: " << this->TubeReach << "\n";
}

vtkPolyData* vtkSegmentedRayCastStudyReader::GetTubesOutput()
{
  return vtkPolyData::SafeDownCast(this->GetOutputDataObject(1));
}

int vtkSegmentedRayCastStudyReader::FillOutputPortInformation(int port, vtkInformation* info)
{
  info->Set(vtkDataObject::DATA_TYPE_NAME(), port == 0 ? "vtkImageData" : "vtkPolyData");
  return 1;
}

namespace
{
std::string Or(const char* s)
{
  return s ? std::string(s) : std::string();
}

// VTK's direction matrix (row-major) from the grid's (GLM, column-major).
void DirectionOf(const segrc::Grid& g, double direction[9])
{
  for (int r = 0; r < 3; ++r)
  {
    for (int c = 0; c < 3; ++c)
    {
      direction[3 * r + c] = g.direction[c][r];
    }
  }
}
} // namespace

bool vtkSegmentedRayCastStudyReader::Load()
{
  segrc::StudyFiles files;
  const std::string name = Or(this->FileName);
  const std::string extension = ".segrc";
  const bool studyFile =
    name.size() > extension.size() &&
    name.compare(name.size() - extension.size(), extension.size(), extension) == 0;
  if (studyFile)
  {
    // A study file names them all; the other file names, when given, override it.
    try
    {
      segrc::StudyReadOptions options;
      options.allowOutsidePaths = this->AllowOutsidePaths;
      files = segrc::ReadStudyFile(name, options);
    }
    catch (const std::exception& e)
    {
      vtkErrorMacro("SegmentedRayCast study: " << e.what());
      this->Study.reset();
      return false;
    }
  }
  else
  {
    files.image = name;
  }
  auto override = [](std::string& file, const char* given)
  {
    if (given && *given)
    {
      file = given;
    }
  };
  override(files.labels, this->LabelFileName);
  override(files.labelDescriptions, this->LabelNamesFileName);
  override(files.tubes, this->TubeFileName);
  if (files.image.empty())
  {
    vtkErrorMacro("SegmentedRayCast study: no image file name");
    return false;
  }
  if (this->Study && SameFiles(this->Study->files, files))
  {
    return true;
  }
  this->Study.reset();
  try
  {
    // The header alone: a rank reads its slices later, in RequestData.
    auto loaded = std::make_unique<Loaded>();
    loaded->files = files;
    loaded->grid = segrc::ReadImageGrid(files.image);
    this->Study = std::move(loaded);
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro("SegmentedRayCast study: " << e.what());
    return false;
  }
  return true;
}

bool vtkSegmentedRayCastStudyReader::LoadSlices(const segrc::Slab& slab, bool whole)
{
  Loaded& loaded = *this->Study;
  const int begin = slab.pieceBegin;
  const int end = slab.pieceEnd;
  // The tubes cut at a smaller reach than asked for now lack some: read them again.
  if (loaded.begin == begin && loaded.end == end && loaded.reach >= this->TubeReach)
  {
    return true;
  }
  loaded.begin = loaded.end = -1;
  try
  {
    segrc::Grid grid;
    loaded.study = whole ? segrc::LoadStudy(loaded.files)
                         : segrc::LoadStudySlices(loaded.files, begin, end, grid);
    // A piece of several keeps only the tubes that reach its slices; the whole tree read goes.
    loaded.reach = whole ? std::numeric_limits<double>::infinity() : this->TubeReach;
    if (!whole)
    {
      loaded.study.tubes = segrc::TubesOfPiece(loaded.study.tubes, slab, loaded.reach);
    }
    if (!loaded.study.moreLayers.empty())
    {
      vtkWarningMacro("SegmentedRayCast study: "
                      << loaded.files.labels
                      << " is a layered segmentation; its first layer is shown");
    }
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro("SegmentedRayCast study: " << e.what());
    return false;
  }
  loaded.begin = begin;
  loaded.end = end;
  return true;
}

int vtkSegmentedRayCastStudyReader::RequestInformation(vtkInformation*,
                                                       vtkInformationVector**,
                                                       vtkInformationVector* outputs)
{
  if (!this->Load())
  {
    return 0;
  }
  const segrc::Grid& g = this->Study->grid;
  vtkInformation* info = outputs->GetInformationObject(0);
  int whole[6] = { 0, g.dims.x - 1, 0, g.dims.y - 1, 0, g.dims.z - 1 };
  info->Set(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), whole, 6);
  info->Set(vtkDataObject::SPACING(), g.spacing.x, g.spacing.y, g.spacing.z);
  info->Set(vtkDataObject::ORIGIN(), g.origin.x, g.origin.y, g.origin.z);
  double direction[9];
  DirectionOf(g, direction);
  info->Set(vtkDataObject::DIRECTION(), direction, 9);
  // Pieces are slabs of whole slices with their own ghosts, whatever extent is asked for.
  info->Set(vtkAlgorithm::CAN_HANDLE_PIECE_REQUEST(), 1);
  outputs->GetInformationObject(1)->Set(vtkAlgorithm::CAN_HANDLE_PIECE_REQUEST(), 1);
  return 1;
}

namespace
{
template<typename ArrayT, typename T>
vtkSmartPointer<vtkDataArray> CopySlices(const T* data, std::size_t begin, std::size_t count)
{
  auto array = vtkSmartPointer<ArrayT>::New();
  array->SetNumberOfValues(static_cast<vtkIdType>(count));
  std::copy(data + begin, data + begin + count, array->GetPointer(0));
  return array;
}

void AddTubes(const segrc::VesselTree& tree, vtkPolyData* out)
{
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  vtkNew<vtkCellArray> lines;
  vtkNew<vtkDoubleArray> radius;
  radius->SetName("Radius");
  vtkNew<vtkIntArray> ids;
  ids->SetName("TubeId");
  vtkNew<vtkIntArray> parents;
  parents->SetName("ParentId");
  vtkNew<vtkIntArray> parentPoints;
  parentPoints->SetName("ParentPoint");
  vtkNew<vtkFloatArray> colors;
  colors->SetName("Color");
  colors->SetNumberOfComponents(4);
  for (const segrc::Tube& tube : tree.Tubes())
  {
    lines->InsertNextCell(static_cast<vtkIdType>(tube.points.size()));
    for (const segrc::TubePoint& p : tube.points)
    {
      lines->InsertCellPoint(
        points->InsertNextPoint(p.positionInWorld.x, p.positionInWorld.y, p.positionInWorld.z));
      radius->InsertNextValue(p.radiusInMm);
    }
    ids->InsertNextValue(tube.id);
    parents->InsertNextValue(tube.parentId);
    parentPoints->InsertNextValue(tube.parentPoint);
    colors->InsertNextTuple4(tube.color.r, tube.color.g, tube.color.b, tube.color.a);
  }
  out->SetPoints(points);
  out->SetLines(lines);
  out->GetPointData()->AddArray(radius);
  out->GetCellData()->AddArray(ids);
  out->GetCellData()->AddArray(parents);
  out->GetCellData()->AddArray(parentPoints);
  out->GetCellData()->AddArray(colors);
}

// The piece the request asks for, and of how many (one whole piece when it names none).
void RequestedPiece(vtkInformation* info, int& piece, int& pieces)
{
  piece = info->Has(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER())
            ? info->Get(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER())
            : 0;
  pieces = info->Has(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES())
             ? info->Get(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES())
             : 1;
}

// The image over the piece's slices, in the whole grid's index space and world geometry.
void SetPieceGeometry(vtkImageData* image, const segrc::Slab& slab)
{
  const segrc::Grid& g = slab.whole;
  image->SetExtent(0, g.dims.x - 1, 0, g.dims.y - 1, slab.pieceBegin, slab.pieceEnd - 1);
  image->SetSpacing(g.spacing.x, g.spacing.y, g.spacing.z);
  image->SetOrigin(g.origin.x, g.origin.y, g.origin.z);
  double direction[9];
  DirectionOf(g, direction);
  image->SetDirectionMatrix(direction);
}

// The grey values as the active scalars "Image", copied in their own type. The study holds the
// piece's slices only, so its first `count` voxels are the piece's.
void AddGreyArray(vtkImageData* image, const segrc::Volume& volume, std::size_t count)
{
  const std::size_t begin = 0;
  vtkSmartPointer<vtkDataArray> grey = volume.Visit(
    [&](const auto* data) -> vtkSmartPointer<vtkDataArray>
    {
      using T = std::remove_const_t<std::remove_pointer_t<decltype(data)>>;
      if constexpr (std::is_same_v<T, std::uint8_t>)
        return CopySlices<vtkUnsignedCharArray>(data, begin, count);
      else if constexpr (std::is_same_v<T, std::int16_t>)
        return CopySlices<vtkShortArray>(data, begin, count);
      else if constexpr (std::is_same_v<T, std::uint16_t>)
        return CopySlices<vtkUnsignedShortArray>(data, begin, count);
      else
        return CopySlices<vtkFloatArray>(data, begin, count);
    });
  grey->SetName("Image");
  image->GetPointData()->AddArray(grey);
  image->GetPointData()->SetActiveScalars("Image");
}

// The ghost slices (the piece's slices that another rank owns) as duplicate points, and the
// slab itself as the field "SegmentedRayCastSlab", which the representation reads back.
void AddGhostsAndSlab(vtkImageData* image, const segrc::Slab& slab, std::size_t count)
{
  const segrc::Grid& g = slab.whole;
  vtkNew<vtkUnsignedCharArray> ghosts;
  ghosts->SetName(vtkDataSetAttributes::GhostArrayName());
  ghosts->SetNumberOfValues(static_cast<vtkIdType>(count));
  const std::size_t slice = static_cast<std::size_t>(g.dims.x) * static_cast<std::size_t>(g.dims.y);
  for (std::size_t v = 0; v < count; ++v)
  {
    const int k = slab.pieceBegin + static_cast<int>(v / slice);
    ghosts->SetValue(
      static_cast<vtkIdType>(v),
      k >= slab.ownedBegin && k < slab.ownedEnd ? 0 : vtkDataSetAttributes::DUPLICATEPOINT);
  }
  image->GetPointData()->AddArray(ghosts);

  vtkNew<vtkIntArray> slabArray;
  slabArray->SetName("SegmentedRayCastSlab");
  for (const int v : { slab.ownedBegin, slab.ownedEnd, slab.pieceBegin, slab.pieceEnd, g.dims.z })
  {
    slabArray->InsertNextValue(v);
  }
  image->GetFieldData()->AddArray(slabArray);
}

// The piece's labels as "Labels", and the objects its slices hold as the fields "LabelValues",
// "LabelNames" and "LabelColors".
void AddLabelArrays(vtkImageData* image, const segrc::LabelMap& labelMap, std::size_t count)
{
  auto labels = CopySlices<vtkUnsignedShortArray>(labelMap.Voxels(), 0, count);
  labels->SetName("Labels");
  image->GetPointData()->AddArray(labels);
  vtkNew<vtkUnsignedShortArray> values;
  values->SetName("LabelValues");
  vtkNew<vtkStringArray> names;
  names->SetName("LabelNames");
  vtkNew<vtkFloatArray> colors;
  colors->SetName("LabelColors");
  colors->SetNumberOfComponents(4);
  for (const segrc::LabelObject& o : labelMap.Objects())
  {
    values->InsertNextValue(o.label);
    names->InsertNextValue(o.name);
    colors->InsertNextTuple4(o.color.r, o.color.g, o.color.b, o.color.a);
  }
  image->GetFieldData()->AddArray(values);
  image->GetFieldData()->AddArray(names);
  image->GetFieldData()->AddArray(colors);
}
} // namespace

int vtkSegmentedRayCastStudyReader::RequestData(vtkInformation*,
                                                vtkInformationVector**,
                                                vtkInformationVector* outputs)
{
  if (!this->Load())
  {
    return 0;
  }
  vtkImageData* image = vtkImageData::GetData(outputs, 0);
  vtkPolyData* tubes = vtkPolyData::GetData(outputs, 1);
  int piece = 0;
  int pieces = 1;
  RequestedPiece(outputs->GetInformationObject(0), piece, pieces);
  segrc::Slab slab;
  try
  {
    slab = segrc::Slab::Split(this->Study->grid, piece, pieces);
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro("SegmentedRayCast study " << this->FileName << ": " << e.what());
    return 0;
  }
  // One piece is the whole study; a rank of several reads its slices and their ghosts alone.
  if (!this->LoadSlices(slab, pieces == 1))
  {
    return 0;
  }
  const segrc::Study& study = this->Study->study;
  SetPieceGeometry(image, slab);
  const std::size_t count = slab.PieceGrid().VoxelCount();
  if (study.image.GetGrid().VoxelCount() != count ||
      (!study.labels.Empty() && study.labels.GetGrid().VoxelCount() != count))
  {
    vtkErrorMacro("SegmentedRayCast study " << this->FileName
                                            << ": the slices read are not the piece's");
    return 0;
  }
  AddGreyArray(image, study.image, count);
  AddGhostsAndSlab(image, slab, count);
  if (!study.labels.Empty())
  {
    AddLabelArrays(image, study.labels, count);
  }
  AddTubes(study.tubes, tubes);
  vtkNew<vtkDoubleArray> reach;
  reach->SetName("SegmentedRayCastTubeReach");
  reach->InsertNextValue(this->Study->reach);
  image->GetFieldData()->AddArray(reach);
  // The tree once more on the image, as field data: a representation has one input, and the
  // renderer needs the tree (its structure decides what a hidden subtree hides).
  segrc::pv::AddTreeFields(study.tubes, image->GetFieldData());
  return 1;
}
