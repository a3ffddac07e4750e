# io/: snapshot round trips in C++, and a check that yt's SWIFT frontend opens
# what we write. Added by tests/CMakeLists.txt.
include(GoogleTest)

add_executable(test_snapshot test_snapshot.cpp)
target_link_libraries(test_snapshot PRIVATE spmhd_io GTest::gtest_main)
target_include_directories(test_snapshot PRIVATE ${PROJECT_SOURCE_DIR}/tests)
gtest_discover_tests(test_snapshot)

add_executable(test_output_folder test_output_folder.cpp)
target_link_libraries(test_output_folder PRIVATE spmhd_io GTest::gtest_main)
target_include_directories(test_output_folder PRIVATE ${PROJECT_SOURCE_DIR}/tests)
gtest_discover_tests(test_output_folder)

add_executable(make_test_snapshot make_test_snapshot.cpp)
target_link_libraries(make_test_snapshot PRIVATE spmhd_io)

# Writes 512 particles in the unit box, then asks Debian's yt to open them.
# The script exits 77 (skipped) where yt is not installed.
set(_yt_snapshot ${CMAKE_CURRENT_BINARY_DIR}/yt_test_snapshot.hdf5)
add_test(NAME yt_opens_snapshot
         COMMAND sh -c [["$0" "$1" 512 && /usr/bin/python3 "$2" "$1" 512 1.0]]
                 $<TARGET_FILE:make_test_snapshot> ${_yt_snapshot}
                 ${CMAKE_CURRENT_SOURCE_DIR}/test_yt_open.py
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(yt_opens_snapshot PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)

# A yt projection of a 16^3 uniform periodic lattice is flat to 1 % (yt reads
# SmoothingLength as the support radius), a SWIFT-style reader recovers the
# density from SmoothingLengths x Kernel gamma, and the old convention fails.
set(_yt_lattice ${CMAKE_CURRENT_BINARY_DIR}/yt_lattice_snapshot.hdf5)
add_test(NAME yt_projection_flat
         COMMAND sh -c [["$0" "$1" 4096 && /usr/bin/python3 "$2" "$1" "$3"]]
                 $<TARGET_FILE:make_test_snapshot> ${_yt_lattice}
                 ${CMAKE_CURRENT_SOURCE_DIR}/test_yt_projection.py
                 ${CMAKE_CURRENT_BINARY_DIR}/yt_projection
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(yt_projection_flat PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 180)

# SWIFT's unit metadata on every dataset of a 1D and a 2D MHD snapshot, as
# swiftsimio reads it (and swiftsimio itself where SWIFTSIMIO_PATH names it).
add_test(NAME swift_unit_metadata
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_swift_units.py
                 $<TARGET_FILE:sph-sod> $<TARGET_FILE:sph-orszag-tang>
                 ${CMAKE_CURRENT_BINARY_DIR}/swift-units)
set_tests_properties(swift_unit_metadata PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)
