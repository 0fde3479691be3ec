// The module's margin QA list: the report's flags in the window, a click (or n) to look at one,
// o to write the object dilated as the user sees it, for correction in 3D Slicer or ITK-SNAP.
#include <cctype>
#include <filesystem>
#include <sstream>

#include <vtkActor2D.h>
#include <vtkCallbackCommand.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCommand.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper2D.h>
#include <vtkProperty2D.h>
#include <vtkRenderer.h>

#include "PrintableText.h"
#include "SegmentedRayCastModule.h"
#include "vtkSegmentedRayCastConversions.h"
#include "vtkSegmentedRayCastPanelWidget.h"
#include "vtkSegmentedRayCastQaListWidget.h"

namespace segrc
{
namespace
{
std::string Fixed(double v)
{
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(v < 10.0 ? 1 : 0);
  out << v;
  return out.str();
}
} // namespace

void SegmentedRayCastModule::ToggleQaList()
{
  if (qa_->GetListVisible())
  {
    qa_->SetListVisible(false);
    ShowQaMarks(-1);
    return;
  }
  if (!qaReport_)
  {
    qaReport_ = std::make_unique<QaReport>(MarginQa(logic_.GetScene()));
    const int* size = renderer_ ? renderer_->GetSize() : nullptr;
    const int width = size && size[0] > 0 ? size[0] : 512;
    const int height = size && size[1] > 0 ? size[1] : 512;
    qaViews_ = QaViews(*qaReport_, logic_.GetScene(), width, height);
    qaLines_.clear();
    std::vector<std::string> lines;
    for (std::size_t v = 0; v < qaViews_.size(); ++v)
    {
      const ObjectQa& o = qaReport_->objects[qaViews_[v].object];
      const ShellStructure& st = o.structures[qaViews_[v].structure];
      std::string why = "likely miss";
      if (st.enclosedSides >= 4)
        why = "in a notch";
      if (st.enclosedSides >= 4 && !st.touchesTubes.empty())
        why = "notch, tube " + std::to_string(st.touchesTubes.front()) + " enters";
      lines.push_back(PrintableText(o.name) + ": " + Fixed(st.volumeMm3) + " mm3 bright, from " +
                      Fixed(st.firstMarginMm) + " mm (" + why + ")");
      qaLines_.push_back({ static_cast<int>(v), qaViews_[v].object });
    }
    for (std::size_t i = 0; i < qaReport_->objects.size(); ++i)
    {
      if (qaReport_->objects[i].edgeOutside)
      {
        lines.push_back(PrintableText(qaReport_->objects[i].name) +
                        ": its edge lies outside its label");
        qaLines_.push_back({ -1, i });
      }
    }
    qa_->SetLines(lines);
    qa_->SetTitle(lines.empty() ? "margin QA: no likely misses (v: hide)"
                                : "margin QA: " + std::to_string(lines.size()) +
                                    " flags (click or n: look, o: write, v: hide)");
  }
  qa_->SetListVisible(true);
}

void SegmentedRayCastModule::SelectFinding(int line)
{
  if (!qaReport_ || line < 0 || line >= static_cast<int>(qaLines_.size()))
  {
    return;
  }
  const QaLine& l = qaLines_[static_cast<std::size_t>(line)];
  const ObjectQa& o = qaReport_->objects[l.object];
  qa_->SetSelected(line);
  ShowQaMarks(l.view);
  if (l.view >= 0)
  {
    const Camera c = ShowQaFinding(logic_, *qaReport_, qaViews_[static_cast<std::size_t>(l.view)]);
    if (renderer_)
    {
      vtkCamera* camera = renderer_->GetActiveCamera();
      camera->SetParallelProjection(0);
      camera->SetViewAngle(c.viewAngle);
      camera->SetFocalPoint(c.focalPoint.x, c.focalPoint.y, c.focalPoint.z);
      camera->SetPosition(c.position.x, c.position.y, c.position.z);
      camera->SetViewUp(c.viewUp.x, c.viewUp.y, c.viewUp.z);
      renderer_->ResetCameraClippingRange();
    }
    panel_->SetReadout(
      PrintableText(o.structures[qaViews_[static_cast<std::size_t>(l.view)].structure].reason));
    return;
  }
  // An edge outside the label: the object alone at the first margin, framed.
  for (std::size_t k = 0; k < logic_.GetScene().Objects().size(); ++k)
  {
    logic_.SetObjectVisible(k, k == o.object);
  }
  logic_.SetLabelMargin(qaReport_->marginsMm.front());
  FrameObjects(static_cast<int>(o.object));
  panel_->SetReadout(PrintableText(o.reason));
}

void SegmentedRayCastModule::AttachQaMarks()
{
  if (!qaMarks_)
  {
    qaMarkPoints_ = vtkSmartPointer<vtkPolyData>::New();
    vtkNew<vtkPolyDataMapper2D> mapper;
    mapper->SetInputData(qaMarkPoints_);
    qaMarks_ = vtkSmartPointer<vtkActor2D>::New();
    qaMarks_->SetMapper(mapper);
    qaMarks_->GetProperty()->SetPointSize(1.0f);
    qaMarks_->VisibilityOff();
    marksCallback_ = vtkSmartPointer<vtkCallbackCommand>::New();
    marksCallback_->SetCallback(&SegmentedRayCastModule::OnRenderStart);
    marksCallback_->SetClientData(this);
  }
  renderer_->AddActor2D(qaMarks_);
  marksObserver_ = renderer_->AddObserver(vtkCommand::StartEvent, marksCallback_);
}

void SegmentedRayCastModule::DetachQaMarks()
{
  renderer_->RemoveObserver(marksObserver_);
  renderer_->RemoveActor2D(qaMarks_);
}

void SegmentedRayCastModule::ShowQaMarks(int view)
{
  qaMarked_ = view;
  if (qaMarks_)
  {
    qaMarks_->SetVisibility(view >= 0);
  }
}

void SegmentedRayCastModule::OnRenderStart(vtkObject*, unsigned long, void* clientData, void*)
{
  auto* module = static_cast<SegmentedRayCastModule*>(clientData);
  // Nothing may leave a VTK observer: a camera the marks cannot use (degenerate while the host
  // sets it up) shows no marks for that frame.
  try
  {
    module->UpdateQaMarks();
  }
  catch (const std::exception&)
  {
    module->qaMarkPoints_->Initialize();
  }
}

void SegmentedRayCastModule::UpdateQaMarks()
{
  const int* size = renderer_ ? renderer_->GetSize() : nullptr;
  if (!qaReport_ || qaMarked_ < 0 || !size || size[0] <= 0 || size[1] <= 0)
  {
    return;
  }
  // Made from the camera the frame is drawn through, so the marks follow a turn or a zoom.
  const Camera camera = CameraFromVtk(renderer_->GetActiveCamera(), size[0], size[1]);
  const QaMarks marks = QaFindingMarks(
    logic_.GetScene(), *qaReport_, qaViews_[static_cast<std::size_t>(qaMarked_)], camera);
  vtkNew<vtkPoints> points;
  vtkNew<vtkCellArray> vertices;
  for (std::uint32_t p : marks.pixels)
  {
    // At the pixel's centre, in the renderer's viewport: the point lights that pixel alone.
    const double x = static_cast<double>(p % static_cast<std::uint32_t>(marks.width)) + 0.5;
    const double y = static_cast<double>(p / static_cast<std::uint32_t>(marks.width)) + 0.5;
    vertices->InsertNextCell(1);
    vertices->InsertCellPoint(points->InsertNextPoint(x, y, 0.0));
  }
  qaMarkPoints_->SetPoints(points);
  qaMarkPoints_->SetVerts(vertices);
  qaMarks_->GetProperty()->SetColor(
    marks.rgb[0] / 255.0, marks.rgb[1] / 255.0, marks.rgb[2] / 255.0);
}

std::string SegmentedRayCastModule::ExportPath(std::size_t object, double marginMm) const
{
  // Beside the study's label map (or image); the working folder for the built-in phantom.
  const StudyFiles& files = logic_.GetStudy().files;
  const std::string near = !files.labels.empty() ? files.labels : files.image;
  const std::filesystem::path folder =
    near.empty() ? std::filesystem::path(".") : std::filesystem::path(near).parent_path();
  std::string name;
  for (const char ch : logic_.GetScene().Object(object).name)
  {
    name += std::isalnum(static_cast<unsigned char>(ch)) ? ch : '_';
  }
  return (folder / (name + "-plus-" + Fixed(marginMm) + "mm.seg.nrrd")).string();
}

void SegmentedRayCastModule::ExportCurrentObject()
{
  // The selected finding's object, else the one label object shown.
  const ObjectQa* found = nullptr;
  std::size_t object = 0;
  const int selected = qa_->GetSelected();
  if (qaReport_ && selected >= 0 && selected < static_cast<int>(qaLines_.size()))
  {
    found = &qaReport_->objects[qaLines_[static_cast<std::size_t>(selected)].object];
    object = found->object;
  }
  else
  {
    int shown = 0;
    for (std::size_t k = 0; k < logic_.GetScene().Objects().size(); ++k)
    {
      if (logic_.GetScene().Object(k).kind == ObjectKind::Label && logic_.IsObjectVisible(k))
      {
        object = k;
        ++shown;
      }
    }
    if (shown != 1)
    {
      panel_->SetReadout(
        "o writes one object: pick a finding (v, then n) or show one label object");
      return;
    }
  }
  const double margin = logic_.Display().LabelMarginOf(object);
  const std::string path = ExportPath(object, margin);
  try
  {
    const auto counts = ExportDilatedObject(logic_.GetScene(), object, margin, found, path);
    std::string text = "wrote " + path + ":";
    for (const auto& [label, n] : counts)
    {
      text += " label " + std::to_string(label) + " " + std::to_string(n) + " voxels;";
    }
    panel_->SetReadout(text);
  }
  catch (const std::exception& e)
  {
    panel_->SetReadout(std::string("not written: ") + e.what());
  }
}

} // namespace segrc
