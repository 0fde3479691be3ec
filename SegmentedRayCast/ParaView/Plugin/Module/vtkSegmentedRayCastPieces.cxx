#include "vtkSegmentedRayCastPieces.h"

#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <vtkCellData.h>
#include <vtkCommunicator.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkIntArray.h>
#include <vtkMatrix3x3.h>
#include <vtkMultiProcessController.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkStringArray.h>
#include <vtkUnsignedShortArray.h>

#include <segrc/Error.h>

namespace segrc::pv
{

namespace
{
[[noreturn]] void Bad(const std::string& what)
{
  throw Error("SegmentedRayCast piece: " + what +
              " (is this a SegmentedRayCast study reader's output?)");
}

std::vector<int> IntArray(vtkFieldData* fields, const char* name, int count)
{
  vtkDataArray* a = fields ? fields->GetArray(name) : nullptr;
  if (a == nullptr || a->GetNumberOfTuples() * a->GetNumberOfComponents() != count)
  {
    Bad(std::string("no field array ") + name);
  }
  std::vector<int> values(static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i)
  {
    values[static_cast<std::size_t>(i)] = static_cast<int>(
      a->GetComponent(i / a->GetNumberOfComponents(), i % a->GetNumberOfComponents()));
  }
  return values;
}

// The array's memory as the core's buffer, kept alive by the scene.
std::shared_ptr<const void> Keep(vtkDataArray* array)
{
  return std::shared_ptr<const void>(array->GetVoidPointer(0),
                                     [keep = vtkSmartPointer<vtkDataArray>(array)](const void*) {});
}

// A piece's tree may have tubes without points: those another rank's slices hold.
TreeValidation PieceTreeValidation()
{
  TreeValidation v;
  v.partial = true;
  return v;
}

VesselTree TreeFromPolylines(vtkPolyData* tubes)
{
  std::vector<Tube> list;
  if (tubes == nullptr || tubes->GetNumberOfCells() == 0)
  {
    return {};
  }
  vtkDataArray* radius = tubes->GetPointData()->GetArray("Radius");
  vtkDataArray* ids = tubes->GetCellData()->GetArray("TubeId");
  vtkDataArray* parents = tubes->GetCellData()->GetArray("ParentId");
  vtkDataArray* parentPoints = tubes->GetCellData()->GetArray("ParentPoint");
  vtkDataArray* colors = tubes->GetCellData()->GetArray("Color");
  if (!radius || !ids || !parents)
  {
    Bad("the tubes lack their Radius, TubeId or ParentId arrays");
  }
  for (vtkIdType c = 0; c < tubes->GetNumberOfCells(); ++c)
  {
    Tube tube;
    tube.id = static_cast<int>(ids->GetTuple1(c));
    tube.parentId = static_cast<int>(parents->GetTuple1(c));
    tube.parentPoint = parentPoints ? static_cast<int>(parentPoints->GetTuple1(c)) : -1;
    if (colors && colors->GetNumberOfComponents() == 4)
    {
      double rgba[4];
      colors->GetTuple(c, rgba);
      tube.color = glm::vec4(rgba[0], rgba[1], rgba[2], rgba[3]);
    }
    vtkIdType n = 0;
    const vtkIdType* points = nullptr;
    tubes->GetCellPoints(c, n, points);
    for (vtkIdType k = 0; k < n; ++k)
    {
      double x[3];
      tubes->GetPoint(points[k], x);
      tube.points.push_back({ glm::dvec3(x[0], x[1], x[2]), radius->GetTuple1(points[k]) });
    }
    list.push_back(std::move(tube));
  }
  return VesselTree::Build(std::move(list), "the tubes' polylines", PieceTreeValidation());
}
} // namespace

void AddTreeFields(const VesselTree& tree, vtkFieldData* fields)
{
  vtkNew<vtkDoubleArray> points;
  points->SetName("TubePoints");
  points->SetNumberOfComponents(4);
  vtkNew<vtkIntArray> table;
  table->SetName("TubeTable");
  table->SetNumberOfComponents(4);
  vtkNew<vtkFloatArray> colors;
  colors->SetName("TubeColors");
  colors->SetNumberOfComponents(4);
  for (const Tube& tube : tree.Tubes())
  {
    for (const TubePoint& p : tube.points)
    {
      points->InsertNextTuple4(
        p.positionInWorld.x, p.positionInWorld.y, p.positionInWorld.z, p.radiusInMm);
    }
    table->InsertNextTuple4(
      tube.id, tube.parentId, tube.parentPoint, static_cast<double>(tube.points.size()));
    colors->InsertNextTuple4(tube.color.r, tube.color.g, tube.color.b, tube.color.a);
  }
  fields->AddArray(points);
  fields->AddArray(table);
  fields->AddArray(colors);
}

VesselTree TreeFromFields(vtkFieldData* fields)
{
  vtkDataArray* points = fields ? fields->GetArray("TubePoints") : nullptr;
  vtkDataArray* table = fields ? fields->GetArray("TubeTable") : nullptr;
  vtkDataArray* colors = fields ? fields->GetArray("TubeColors") : nullptr;
  if (!points || !table || !colors)
  {
    return {};
  }
  if (points->GetNumberOfComponents() != 4 || table->GetNumberOfComponents() != 4 ||
      colors->GetNumberOfComponents() != 4 ||
      colors->GetNumberOfTuples() != table->GetNumberOfTuples())
  {
    Bad("the tubes' field arrays do not agree");
  }
  std::vector<Tube> list;
  vtkIdType next = 0;
  for (vtkIdType t = 0; t < table->GetNumberOfTuples(); ++t)
  {
    double row[4];
    double rgba[4];
    table->GetTuple(t, row);
    colors->GetTuple(t, rgba);
    Tube tube;
    tube.id = static_cast<int>(row[0]);
    tube.parentId = static_cast<int>(row[1]);
    tube.parentPoint = static_cast<int>(row[2]);
    tube.color = glm::vec4(rgba[0], rgba[1], rgba[2], rgba[3]);
    const auto count = static_cast<vtkIdType>(row[3]);
    if (count < 0 || next + count > points->GetNumberOfTuples())
    {
      Bad("the tubes' table counts more points than there are");
    }
    for (vtkIdType k = 0; k < count; ++k, ++next)
    {
      double p[4];
      points->GetTuple(next, p);
      tube.points.push_back({ glm::dvec3(p[0], p[1], p[2]), p[3] });
    }
    list.push_back(std::move(tube));
  }
  return VesselTree::Build(std::move(list), "the tubes' field data", PieceTreeValidation());
}

std::vector<LabelObject> ObjectsFromReader(vtkImageData* image)
{
  std::vector<LabelObject> objects;
  vtkFieldData* fields = image ? image->GetFieldData() : nullptr;
  vtkDataArray* values = fields ? fields->GetArray("LabelValues") : nullptr;
  if (values == nullptr)
  {
    return objects;
  }
  vtkDataArray* colors = fields->GetArray("LabelColors");
  auto* names = vtkStringArray::SafeDownCast(fields->GetAbstractArray("LabelNames"));
  if (!colors || !names || colors->GetNumberOfComponents() != 4 ||
      colors->GetNumberOfTuples() != values->GetNumberOfTuples() ||
      names->GetNumberOfValues() != values->GetNumberOfTuples())
  {
    Bad("the label objects' field arrays do not agree");
  }
  for (vtkIdType i = 0; i < values->GetNumberOfTuples(); ++i)
  {
    double rgba[4];
    colors->GetTuple(i, rgba);
    objects.push_back({ static_cast<std::uint16_t>(values->GetTuple1(i)),
                        names->GetValue(i),
                        glm::vec4(rgba[0], rgba[1], rgba[2], rgba[3]) });
  }
  return objects;
}

Agreement Agree(const std::vector<LabelObject>& local,
                bool mine,
                vtkMultiProcessController* controller)
{
  Agreement agreement;
  agreement.objects = local;
  agreement.everyRankHasItsPiece = mine;
  if (controller == nullptr || controller->GetNumberOfProcesses() < 2)
  {
    return agreement;
  }
  // Each rank's list as text, one object a line ("label r g b a name"), a first line saying
  // whether it has its piece; gathered to every rank (its length first).
  std::ostringstream text;
  text.precision(9);
  text << (mine ? 1 : 0) << "\n";
  for (const LabelObject& o : local)
  {
    text << o.label << ' ' << o.color.r << ' ' << o.color.g << ' ' << o.color.b << ' ' << o.color.a
         << ' ' << o.name << "\n";
  }
  const std::string sent = text.str();
  const int ranks = controller->GetNumberOfProcesses();
  const vtkIdType length = static_cast<vtkIdType>(sent.size());
  std::vector<vtkIdType> lengths(static_cast<std::size_t>(ranks));
  controller->AllGather(&length, lengths.data(), 1);
  std::vector<vtkIdType> offsets(static_cast<std::size_t>(ranks), 0);
  for (int r = 1; r < ranks; ++r)
  {
    offsets[r] = offsets[r - 1] + lengths[r - 1];
  }
  std::string all(static_cast<std::size_t>(offsets.back() + lengths.back()), '\0');
  controller->AllGatherV(sent.data(), all.data(), length, lengths.data(), offsets.data());
  std::map<std::uint16_t, LabelObject> merged;
  for (int r = 0; r < ranks; ++r)
  {
    std::istringstream in(
      all.substr(static_cast<std::size_t>(offsets[r]), static_cast<std::size_t>(lengths[r])));
    int has = 0;
    in >> has;
    agreement.everyRankHasItsPiece = agreement.everyRankHasItsPiece && has == 1;
    unsigned label = 0;
    LabelObject o;
    while (in >> label >> o.color.r >> o.color.g >> o.color.b >> o.color.a)
    {
      in.get(); // the space before the name
      std::getline(in, o.name);
      o.label = static_cast<std::uint16_t>(label);
      merged.emplace(o.label, o); // the same on every rank that has it
    }
  }
  agreement.objects.clear();
  for (const auto& entry : merged)
  {
    agreement.objects.push_back(entry.second);
  }
  return agreement;
}

namespace
{
// The whole grid and this piece's slices, from the image's extent, geometry and the reader's
// "SegmentedRayCastSlab" field (owned begin, owned end, piece begin, piece end, whole depth).
Slab SlabFromReader(vtkImageData* image)
{
  const std::vector<int> s = IntArray(image->GetFieldData(), "SegmentedRayCastSlab", 5);
  int extent[6];
  image->GetExtent(extent);
  Grid whole;
  whole.dims = { extent[1] - extent[0] + 1, extent[3] - extent[2] + 1, s[4] };
  if (extent[0] != 0 || extent[2] != 0 || extent[4] != s[2] || extent[5] != s[3] - 1)
  {
    Bad("the image's extent is not its slab's");
  }
  double spacing[3];
  double origin[3];
  image->GetSpacing(spacing);
  image->GetOrigin(origin);
  whole.spacing = { spacing[0], spacing[1], spacing[2] };
  whole.origin = { origin[0], origin[1], origin[2] };
  const vtkMatrix3x3* direction = image->GetDirectionMatrix();
  for (int r = 0; r < 3; ++r)
  {
    for (int c = 0; c < 3; ++c)
    {
      whole.direction[c][r] = direction->GetElement(r, c);
    }
  }
  Slab slab;
  slab.whole = whole;
  slab.ownedBegin = s[0];
  slab.ownedEnd = s[1];
  slab.pieceBegin = s[2];
  slab.pieceEnd = s[3];
  return slab;
}

// The "Image" array over the piece's grid as the core's volume, sharing the array's memory.
Volume VolumeFromReader(vtkImageData* image, const Grid& grid)
{
  vtkDataArray* grey = image->GetPointData()->GetArray("Image");
  if (grey == nullptr || grey->GetNumberOfComponents() != 1 ||
      static_cast<std::size_t>(grey->GetNumberOfTuples()) != grid.VoxelCount())
  {
    Bad("no one-component \"Image\" array over the piece");
  }
  ScalarType type = ScalarType::Float32;
  switch (grey->GetDataType())
  {
    case VTK_UNSIGNED_CHAR:
      type = ScalarType::UInt8;
      break;
    case VTK_SHORT:
      type = ScalarType::Int16;
      break;
    case VTK_UNSIGNED_SHORT:
      type = ScalarType::UInt16;
      break;
    case VTK_FLOAT:
      type = ScalarType::Float32;
      break;
    default:
      Bad("the \"Image\" array's type is not one the renderer samples");
  }
  return Volume(grid, type, Keep(grey), grey->GetVoidPointer(0));
}

// The "Labels" array over the piece's grid as the core's label map (shared), or an empty map
// when the study has no labels.
LabelMap LabelsFromReader(vtkImageData* image, const Grid& grid)
{
  vtkDataArray* l = image->GetPointData()->GetArray("Labels");
  if (l == nullptr)
  {
    return LabelMap();
  }
  if (l->GetDataType() != VTK_UNSIGNED_SHORT || l->GetNumberOfComponents() != 1 ||
      static_cast<std::size_t>(l->GetNumberOfTuples()) != grid.VoxelCount())
  {
    Bad("the \"Labels\" array is not unsigned short over the piece");
  }
  return LabelMap(grid, Keep(l), static_cast<const std::uint16_t*>(l->GetVoidPointer(0)));
}
} // namespace

Piece PieceFromReader(vtkImageData* image,
                      vtkPolyData* tubes,
                      const std::vector<LabelObject>* objects)
{
  if (image == nullptr)
  {
    Bad("no image");
  }
  vtkFieldData* fields = image->GetFieldData();
  Piece piece;
  piece.slab = SlabFromReader(image);
  const Grid grid = piece.slab.PieceGrid();
  Volume volume = VolumeFromReader(image, grid);
  LabelMap labels = LabelsFromReader(image, grid);
  const std::vector<LabelObject> own =
    objects ? std::vector<LabelObject>{} : ObjectsFromReader(image);
  piece.scene = MakePieceScene(piece.slab,
                               std::move(volume),
                               labels,
                               objects ? *objects : own,
                               tubes ? TreeFromPolylines(tubes) : TreeFromFields(fields));
  if (vtkDataArray* reach = fields->GetArray("SegmentedRayCastTubeReach"))
  {
    piece.tubeReach = reach->GetNumberOfTuples() == 1 ? reach->GetTuple1(0) : 0.0;
  }
  return piece;
}

ControllerExchange::ControllerExchange(vtkMultiProcessController* controller)
  : controller_(controller)
{
  if (controller_ == nullptr)
  {
    throw Error("SegmentedRayCast: no multi-process controller");
  }
}

namespace
{
template<typename T, typename U = T>
void Reduce(vtkMultiProcessController* c, std::vector<T>& values, int op, std::size_t& bytes)
{
  std::vector<T> result(values.size());
  if (!c->AllReduce(reinterpret_cast<const U*>(values.data()),
                    reinterpret_cast<U*>(result.data()),
                    static_cast<vtkIdType>(values.size()),
                    op))
  {
    throw Error("SegmentedRayCast: an all-reduction between the ranks failed");
  }
  values.swap(result);
  bytes += values.size() * sizeof(T);
}
} // namespace

int ControllerExchange::Rank() const
{
  return controller_->GetLocalProcessId();
}

int ControllerExchange::Ranks() const
{
  return controller_->GetNumberOfProcesses();
}

void ControllerExchange::AllMin(std::vector<double>& v)
{
  Reduce(controller_, v, vtkCommunicator::MIN_OP, bytes_);
}
void ControllerExchange::AllMax(std::vector<double>& v)
{
  Reduce(controller_, v, vtkCommunicator::MAX_OP, bytes_);
}
void ControllerExchange::AllMin(std::vector<float>& v)
{
  Reduce(controller_, v, vtkCommunicator::MIN_OP, bytes_);
}
void ControllerExchange::AllMax(std::vector<float>& v)
{
  Reduce(controller_, v, vtkCommunicator::MAX_OP, bytes_);
}
void ControllerExchange::AllMin(std::vector<std::uint64_t>& v)
{
  static_assert(sizeof(unsigned long long) == sizeof(std::uint64_t), "64-bit keys");
  Reduce<std::uint64_t, unsigned long long>(controller_, v, vtkCommunicator::MIN_OP, bytes_);
}
void ControllerExchange::AllGather(const std::vector<float>& mine, std::vector<float>& all)
{
  all.resize(mine.size() * static_cast<std::size_t>(Ranks()));
  if (!controller_->AllGather(mine.data(), all.data(), static_cast<vtkIdType>(mine.size())))
  {
    throw Error("SegmentedRayCast: an all-gather between the ranks failed");
  }
  bytes_ += mine.size() * sizeof(float);
}

} // namespace segrc::pv
