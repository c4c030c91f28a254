include(GoogleTest)

# Support for tests that run the programs as a user does.
add_library(test_support STATIC support/run_command.cpp)
target_include_directories(test_support PUBLIC .)

add_executable(engine_tests
  engine/bounds3_test.cpp
  engine/bpt_reader_test.cpp
  engine/diagonal_slabs_test.cpp
  engine/committed_teapot_test.cpp
  engine/kd_equivalence_test.cpp
  engine/kd_packet_test.cpp
  engine/kd_structure_test.cpp
  engine/kdtrace_command_test.cpp
  engine/ray_packet_test.cpp
  engine/render_test.cpp
  engine/sah_event_test.cpp
  engine/sah_positions_test.cpp
  engine/scene_loader_test.cpp
  engine/teapot_test.cpp
  engine/thread_pool_test.cpp
  engine/test_scenes.cpp
  engine/triangle_clipping_test.cpp)
target_link_libraries(engine_tests PRIVATE kdtrace_engine test_support ZLIB::ZLIB GTest::gtest_main)
target_link_libraries(engine_tests PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(engine_tests PRIVATE
  KDTRACE_SOURCE_DIR="${CMAKE_SOURCE_DIR}" KDTRACE_BINARY="$<TARGET_FILE:kdtrace>"
  CLASSIC_BINARY_DIR="${CMAKE_BINARY_DIR}/classic")
add_dependencies(engine_tests kdtrace classic_bruteforce_unfused classic_kdtree_unfused)
gtest_discover_tests(engine_tests)

# The classic program's tree, box and triangle tests (the tree built C++11).
add_executable(classic_tests
  classic/classic_box_test.cpp
  classic/classic_triangle_test.cpp
  classic/classic_kdtree_test.cpp)
target_link_libraries(classic_tests PRIVATE classic_tree kdtrace_engine GTest::gtest_main)
gtest_discover_tests(classic_tests)

# The classic program's binaries run as a user runs them.
add_executable(classic_program_tests classic/classic_program_test.cpp)
target_link_libraries(classic_program_tests PRIVATE classic_tree kdtrace_engine test_support GTest::gtest_main)
target_compile_definitions(classic_program_tests PRIVATE
  KDTRACE_SOURCE_DIR="${CMAKE_SOURCE_DIR}" CLASSIC_BINARY_DIR="${CMAKE_BINARY_DIR}/classic")
add_dependencies(classic_program_tests classic_bruteforce classic_kdtree classic_plain
  classic_bruteforce_unfused classic_kdtree_unfused)
gtest_discover_tests(classic_program_tests)

add_test(NAME classic_assignment_command_lines
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/classic/classic_build_test.sh ${CMAKE_SOURCE_DIR}/classic)

find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME classic_measure_script
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/classic/measure_test.py)

# scripts/ladder.py's rungs each render brute force's image, and its last
# row traces as the bench's tree does.
add_test(NAME ladder_rungs_render_brute_forces_image
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/engine/ladder_test.py $<TARGET_FILE:kdtrace>)

# The example of the engine in a program of one's own: its tree's answers
# equal brute force's (its exit code says so).
add_test(NAME example_ray_queries COMMAND ray_queries)
