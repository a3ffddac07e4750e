include(GoogleTest)

# One test executable per source folder, mirroring engine/ physics/ io/ apps/.
function(spmhd_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE spmhd_sod GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
endfunction()

add_subdirectory(io)
