# segrc_widgets: Qt-free VTK widgets. They depend on VTK's interaction widgets and report what the
# user did; they never see Logic, ITK or the mapper (the module wires them to the logic).
segrc_add_library(segrc_widgets NAME Widgets INSTALL EXPORT SegmentedRayCastVTKTargets
  SOURCES TextBoxes.h vtkSegmentedRayCastDilationWidget.cxx vtkSegmentedRayCastPanelWidget.cxx vtkSegmentedRayCastQaListWidget.cxx
  HEADERS vtkSegmentedRayCastDilationWidget.h vtkSegmentedRayCastPanelWidget.h vtkSegmentedRayCastQaListWidget.h)
# The core only for DisplayLimits (the sliders' ranges); nothing of the mapper.
target_link_libraries(segrc_widgets PUBLIC VTK::InteractionWidgets VTK::RenderingCore
  PRIVATE segrc_core VTK::RenderingAnnotation VTK::RenderingFreeType segrc_vtk_warnings)
# Exported with the Rendering component.
