# A separate project that uses SegmentedRayCast as an installed package, the way another CMake
# project would. Configured by .ci/test with CMAKE_PREFIX_PATH pointing at the install tree.
cmake_minimum_required(VERSION 3.20)
project(SegmentedRayCastConsumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(SegmentedRayCast 0.1 REQUIRED)
add_executable(segrc_consumer Consumer.cxx)
target_link_libraries(segrc_consumer PRIVATE SegmentedRayCast::Core SegmentedRayCast::Logic)
