cmake_minimum_required(VERSION 3.25)
project(kdtrace LANGUAGES CXX)

# The engine is C++17 throughout; only classic/ is C++11, as the
# assignment demands.
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
# The instruction set to build for: this machine's by default; an older one
# (x86-64-v3, AVX2) to compare with machines without AVX-512, or to run
# under valgrind, which does not know AVX-512.
set(KDTRACE_ARCH native CACHE STRING "the -march the engine is built for")
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -march=${KDTRACE_ARCH}")

include(cmake/Dependencies.cmake)

# The Newell teapot's patch data, embedded so that the engine needs no file
# to run.
set(TEAPOT_DATA_SOURCE ${CMAKE_BINARY_DIR}/generated/newell_teapot_bpt.cpp)
add_custom_command(
  OUTPUT ${TEAPOT_DATA_SOURCE}
  COMMAND ${CMAKE_COMMAND} -DINPUT=${CMAKE_SOURCE_DIR}/data/newell-teapot.bpt
          -DOUTPUT=${TEAPOT_DATA_SOURCE} -DSYMBOL=kNewellTeapotBpt
          -P ${CMAKE_SOURCE_DIR}/cmake/EmbedText.cmake
  DEPENDS ${CMAKE_SOURCE_DIR}/data/newell-teapot.bpt ${CMAKE_SOURCE_DIR}/cmake/EmbedText.cmake
  COMMENT "Embedding data/newell-teapot.bpt")

add_library(kdtrace_engine
  src/accel/kd/kd_build_support.cpp
  src/accel/kd/kd_builder.cpp
  src/accel/kd/kd_options.cpp
  src/accel/kd/cluster_ropes.cpp
  src/accel/kd/leaf_clusters.cpp
  src/accel/kd/middle_split_builder.cpp
  src/accel/kd/sah_builder.cpp
  src/geometry/diagonal_slabs.cpp
  src/geometry/triangle_clipping.cpp
  src/render/camera.cpp
  src/render/heatmap.cpp
  src/render/image.cpp
  src/render/renderer.cpp
  src/render/thread_pool.cpp
  src/scene/bezier_patch.cpp
  src/scene/bpt_reader.cpp
  src/scene/obj_loader.cpp
  src/scene/obj_writer.cpp
  src/scene/ply_loader.cpp
  src/scene/scene_loader.cpp
  src/scene/teapot.cpp
  src/scene/tinyobjloader.cpp
  src/scene/vertex_normals.cpp
  src/scene/weld.cpp
  ${TEAPOT_DATA_SOURCE})
target_include_directories(kdtrace_engine PUBLIC src)
target_include_directories(kdtrace_engine SYSTEM PRIVATE ${STB_INCLUDE_DIR})
target_link_libraries(kdtrace_engine PRIVATE assimp::assimp ZLIB::ZLIB)
target_compile_options(kdtrace_engine PRIVATE -Wall -Wextra -pedantic)
# Without fused multiply-adds every path computes a ray's arithmetic the
# same way, so that accelerators agree with brute force to the bit. PUBLIC:
# the header-only traversals compile into whatever uses them.
target_compile_options(kdtrace_engine PUBLIC -ffp-contract=off)

add_executable(kdtrace
  src/cli/accelerator_options.cpp
  src/bench/core_probe.cpp
  src/cli/bench_command.cpp
  src/cli/commands.cpp
  src/cli/main.cpp
  src/cli/output_file.cpp
  src/cli/progress_bar.cpp
  src/cli/render_command.cpp
  src/cli/statistics_table.cpp
  src/cli/teapot_command.cpp)
target_link_libraries(kdtrace PRIVATE kdtrace_engine CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_options(kdtrace PRIVATE -Wall -Wextra -pedantic)
set_target_properties(kdtrace PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
# Embree is only the benchmark's comparator: without it the bench measures
# the engine alone (scripts/bench installs it).
find_package(Threads REQUIRED)
target_link_libraries(kdtrace PRIVATE Threads::Threads)
# The bench names the instruction set the engine was built for.
target_compile_definitions(kdtrace PRIVATE KDTRACE_ARCH_NAME="${KDTRACE_ARCH}")
find_package(embree 3 CONFIG QUIET)
if(embree_FOUND)
  target_sources(kdtrace PRIVATE src/bench/embree_scene.cpp)
  target_link_libraries(kdtrace PRIVATE embree)
  target_compile_definitions(kdtrace PRIVATE KDTRACE_HAVE_EMBREE)
endif()
# Valgrind's client requests, where its headers are installed: under
# callgrind the bench then counts its traces alone (no-ops otherwise).
include(CheckIncludeFileCXX)
check_include_file_cxx(valgrind/callgrind.h KDTRACE_HAVE_CALLGRIND_H)
if(KDTRACE_HAVE_CALLGRIND_H)
  target_compile_definitions(kdtrace PRIVATE KDTRACE_HAVE_CALLGRIND)
endif()

# How a program of one's own queries the engine (README, "The engine in a
# program of one's own").
add_executable(ray_queries examples/ray_queries.cpp)
target_link_libraries(ray_queries PRIVATE kdtrace_engine)
target_compile_options(ray_queries PRIVATE -Wall -Wextra -pedantic)
set_target_properties(ray_queries PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

add_subdirectory(classic)

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
