// VTK PolyData centrelines (VMTK, TubeTK exports): one tube per polyline, radius from a point
// array.
#include <algorithm>
#include <sstream>

#include <vtkCallbackCommand.h>
#include <vtkCellArray.h>
#include <vtkCommand.h>
#include <vtkDataArray.h>
#include <vtkIdList.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkPolyDataReader.h>
#include <vtkSmartPointer.h>
#include <vtkXMLPolyDataReader.h>

#include "Error.h"
#include "TubeTreeIOPrivate.h"

namespace segrc
{

namespace
{
// VTK readers report problems as events, not exceptions; collect them to put in our error.
void CollectMessage(vtkObject*, unsigned long, void* clientData, void* callData)
{
  auto* messages = static_cast<std::string*>(clientData);
  if (callData)
  {
    std::string text = static_cast<const char*>(callData);
    text.erase(std::remove(text.begin(), text.end(), '\n'), text.end());
    *messages += (messages->empty() ? "" : "; ") + text;
  }
}

vtkSmartPointer<vtkPolyData> ReadPolyData(const std::string& path, bool xml)
{
  std::string messages;
  vtkNew<vtkCallbackCommand> collect;
  collect->SetCallback(CollectMessage);
  collect->SetClientData(&messages);
  vtkSmartPointer<vtkPolyData> output;
  bool failed = false;
  if (xml)
  {
    vtkNew<vtkXMLPolyDataReader> reader;
    reader->AddObserver(vtkCommand::ErrorEvent, collect);
    reader->AddObserver(vtkCommand::WarningEvent, collect);
    reader->SetFileName(path.c_str());
    if (!reader->CanReadFile(path.c_str()))
    {
      throw Error(path + ": not a VTK XML PolyData (.vtp) file");
    }
    reader->Update();
    failed = reader->GetErrorCode() != 0 || !messages.empty();
    output = reader->GetOutput();
  }
  else
  {
    vtkNew<vtkPolyDataReader> reader;
    reader->AddObserver(vtkCommand::ErrorEvent, collect);
    reader->SetFileName(path.c_str());
    if (!reader->IsFilePolyData())
    {
      throw Error(path + ": not a VTK legacy PolyData file");
    }
    reader->Update();
    failed = !messages.empty();
    output = reader->GetOutput();
  }
  if (failed || !output)
  {
    throw Error(path + ": reading the PolyData failed" + (messages.empty() ? "" : ": " + messages));
  }
  return output;
}

vtkDataArray* FindRadius(vtkPolyData* poly, const std::string& path, const std::string& requested)
{
  vtkPointData* pd = poly->GetPointData();
  const std::vector<std::string> names =
    requested.empty() ? std::vector<std::string>{ "Radius", "MaximumInscribedSphereRadius" }
                      : std::vector<std::string>{ requested };
  for (const std::string& name : names)
  {
    vtkDataArray* array = pd->GetArray(name.c_str());
    if (array && array->GetNumberOfComponents() == 1)
    {
      return array;
    }
  }
  std::ostringstream available;
  for (int a = 0; a < pd->GetNumberOfArrays(); ++a)
  {
    available << (a ? ", " : "") << (pd->GetArrayName(a) ? pd->GetArrayName(a) : "(unnamed)");
  }
  throw Error(
    path + ": no one-component point array named " +
    (requested.empty() ? std::string("Radius or MaximumInscribedSphereRadius") : requested) +
    " holds the radius (point arrays: " + (available.str().empty() ? "none" : available.str()) +
    "); name the radius array with the radius-array option");
}
} // namespace

VesselTree ReadCenterlineFile(const std::string& path, const TubeReadOptions& options)
{
  const bool xml = path.size() >= 4 && (path.substr(path.size() - 4) == ".vtp" ||
                                        path.substr(path.size() - 4) == ".VTP");
  vtkSmartPointer<vtkPolyData> poly = ReadPolyData(path, xml);
  vtkCellArray* lines = poly->GetLines();
  if (!lines || lines->GetNumberOfCells() == 0)
  {
    throw Error(path + ": the PolyData holds no polylines (centrelines)");
  }
  vtkDataArray* radius = FindRadius(poly, path, options.radiusArray);
  std::vector<Tube> tubes;
  vtkNew<vtkIdList> ids;
  for (vtkIdType cell = 0; cell < lines->GetNumberOfCells(); ++cell)
  {
    lines->GetCellAtId(cell, ids);
    Tube tube;
    tube.id = static_cast<int>(cell) + 1;
    tube.name = "line " + std::to_string(cell);
    for (vtkIdType k = 0; k < ids->GetNumberOfIds(); ++k)
    {
      double x[3];
      poly->GetPoint(ids->GetId(k), x);
      tube.points.push_back({ { x[0], x[1], x[2] }, radius->GetTuple1(ids->GetId(k)) });
    }
    if (tube.points.empty())
    {
      continue;
    }
    tubes.push_back(std::move(tube));
  }
  return FinishTree(std::move(tubes), path, options, /*linkCenterlines=*/true);
}

} // namespace segrc
