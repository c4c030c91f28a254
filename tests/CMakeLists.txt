include(GoogleTest)

add_executable(engine_tests
  teapot_test.cpp
  bpt_reader_test.cpp)
target_link_libraries(engine_tests PRIVATE kdtrace_engine GTest::gtest_main)
gtest_discover_tests(engine_tests PROPERTIES ENVIRONMENT "KDTRACE_SOURCE_DIR=${CMAKE_SOURCE_DIR}")
