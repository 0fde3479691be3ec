# segrc_widgets: Qt-free VTK widgets. They depend on VTK's interaction widgets and report what the
# user did; they never see Logic or ITK (the module wires them to the logic).
segrc_add_library(segrc_widgets NAME Widgets
  SOURCES vtkSegmentedRayCastDilationWidget.cxx vtkSegmentedRayCastPanelWidget.cxx
  HEADERS vtkSegmentedRayCastDilationWidget.h vtkSegmentedRayCastPanelWidget.h)
target_link_libraries(segrc_widgets PUBLIC segrc_rendering VTK::InteractionWidgets VTK::RenderingCore
  PRIVATE VTK::RenderingAnnotation VTK::RenderingFreeType segrc_vtk_warnings)
