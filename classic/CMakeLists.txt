# The classic program built the way the assignment's command lines build it:
#   g++ -Wall -pedantic -std=c++11 -march=native -mfpmath=sse -msse -O3
#       -D OPTIMIZED_INTERSECTS [-D USE_KDTREE] raytracer.cc statistics.cc kdtree.cc
# The tests run these binaries; tests/classic_build_test.sh also runs the
# command lines verbatim.
set(CLASSIC_SOURCES raytracer.cc statistics.cc kdtree.cc)
set(CLASSIC_FLAGS -Wall -pedantic -march=native -mfpmath=sse -msse -O3)

function(add_classic_variant name)
  add_executable(${name} ${CLASSIC_SOURCES})
  set_target_properties(${name} PROPERTIES CXX_STANDARD 11 CXX_EXTENSIONS OFF
                                           RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/classic)
  target_compile_options(${name} PRIVATE ${CLASSIC_FLAGS})
  target_compile_definitions(${name} PRIVATE ${ARGN})
endfunction()

add_classic_variant(classic_bruteforce OPTIMIZED_INTERSECTS)
add_classic_variant(classic_kdtree OPTIMIZED_INTERSECTS USE_KDTREE)
add_classic_variant(classic_plain)

# -march=native lets g++ fuse multiplies and adds, differently where the
# tests are inlined into the brute-force loop and where the tree calls
# them: the last bit of a colour can then differ. Without fusion both
# builds compute the same arithmetic, and the tests demand identical images.
function(add_unfused_variant name)
  add_classic_variant(${name} ${ARGN})
  target_compile_options(${name} PRIVATE -ffp-contract=off)
endfunction()
add_unfused_variant(classic_bruteforce_unfused OPTIMIZED_INTERSECTS)
add_unfused_variant(classic_kdtree_unfused OPTIMIZED_INTERSECTS USE_KDTREE)

# The tree and the statistics as a library, for the unit tests. Unfused like
# the tests that compare it with their own brute-force loop.
add_library(classic_tree STATIC kdtree.cc statistics.cc)
set_target_properties(classic_tree PROPERTIES CXX_STANDARD 11 CXX_EXTENSIONS OFF)
target_compile_options(classic_tree PRIVATE ${CLASSIC_FLAGS} -ffp-contract=off)
