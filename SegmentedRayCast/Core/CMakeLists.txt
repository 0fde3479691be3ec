# segrc_core: the data model and the method, plain C++17 + GLM. It must never see VTK or ITK.
segrc_add_library(segrc_core NAME Core INSTALL
  SOURCES BoundaryVoxels.cxx BrickExtremes.cxx Camera.cxx CoarseSpheres.cxx CoveredObjects.cxx DataWindow.cxx DepthBuffers.cxx DisplayState.cxx Grid.cxx DeepGate.cxx LabelMap.cxx MarginPixels.cxx MarginQa.cxx ObjectDistance.cxx Parallel.cxx Phantom.cxx PieceRendering.cxx PrintableText.cxx
    RayCasting.cxx RayCasting.h Renderer.cxx SampleEight.h SampleFour.h SamplePathChoice.cxx Scene.cxx StandardViews.cxx Threshold.cxx Tint.cxx TransferFunction.cxx
    TransferFunctionPresets.cxx VesselTree.cxx Volume.cxx
  HEADERS BoundaryVoxels.h BrickExtremes.h Bounds.h Camera.h CoarseSpheres.h CoveredObjects.h DataWindow.h DepthBuffers.h DisplayState.h Error.h Geometry.h Grid.h DeepGate.h LabelMap.h MarginPixels.h MarginQa.h ObjectDistance.h Parallel.h Phantom.h PieceRendering.h PrintableText.h Renderer.h
    Scene.h StandardViews.h Threshold.h Tint.h TransferFunction.h TransferFunctionPresets.h VesselTree.h Volume.h)
target_link_libraries(segrc_core PUBLIC glm::glm Threads::Threads PRIVATE $<BUILD_INTERFACE:segrc_warnings>)
