spmhd_test(test_apps test_sod.cpp)

add_test(NAME sph_sod_cli
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_cli.sh $<TARGET_FILE:sph-sod>
                 ${PROJECT_SOURCE_DIR}/tests/io/test_yt_open.py ${CMAKE_CURRENT_BINARY_DIR}/cli)
set_tests_properties(sph_sod_cli PROPERTIES TIMEOUT 300)
