include(GoogleTest)

# Test support compiled once: the reference neighbour searches (nanoflann's
# KD-tree, brute force) that the engine's own search is checked against.
add_library(spmhd_test_support STATIC support/reference_neighbours.cpp)
target_include_directories(spmhd_test_support PUBLIC ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(spmhd_test_support PUBLIC spmhd_engine)

# One test executable per source folder, mirroring engine/ physics/ io/ apps/.
function(spmhd_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE spmhd_sod spmhd_test_support GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
endfunction()

add_subdirectory(physics)
add_subdirectory(engine)
add_subdirectory(io)
add_subdirectory(apps)
add_subdirectory(bench)
