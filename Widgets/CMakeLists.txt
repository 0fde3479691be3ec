# segrc_widgets: Qt-free VTK widgets. They depend on VTK's interaction widgets and report what the
# user did; they never see Logic or ITK (the module wires them to the logic).
set(headers vtkSegmentedRayCastDilationWidget.h vtkSegmentedRayCastPanelWidget.h)
add_library(segrc_widgets SHARED vtkSegmentedRayCastDilationWidget.cxx vtkSegmentedRayCastPanelWidget.cxx ${headers})
add_library(SegmentedRayCast::Widgets ALIAS segrc_widgets)
set_target_properties(segrc_widgets PROPERTIES OUTPUT_NAME SegmentedRayCastWidgets
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
generate_export_header(segrc_widgets BASE_NAME segrc_widgets)
target_include_directories(segrc_widgets PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}>)
target_link_libraries(segrc_widgets PUBLIC segrc_rendering VTK::InteractionWidgets VTK::RenderingCore
  PRIVATE VTK::RenderingAnnotation VTK::RenderingFreeType segrc_vtk_warnings segrc_sanitizers)
