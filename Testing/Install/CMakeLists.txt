# A separate project that uses SegmentedRayCast as an installed package, the way another CMake
# project would. Configured by .ci/test with CMAKE_PREFIX_PATH pointing at the install tree.
cmake_minimum_required(VERSION 3.20)
project(SegmentedRayCastConsumer LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(SegmentedRayCast 0.1 REQUIRED COMPONENTS Rendering)
add_executable(segrc_consumer Consumer.cxx)
target_link_libraries(segrc_consumer PRIVATE SegmentedRayCast::Core SegmentedRayCast::Logic)
# The mapper, in a VTK window of the consumer's own.
find_package(VTK REQUIRED COMPONENTS RenderingOpenGL2 RenderingVolumeOpenGL2)
add_executable(segrc_render_consumer RenderConsumer.cxx)
target_link_libraries(segrc_render_consumer PRIVATE SegmentedRayCast::Rendering SegmentedRayCast::Logic
  VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2)
vtk_module_autoinit(TARGETS segrc_render_consumer MODULES VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2)
