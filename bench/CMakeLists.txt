# Whole-step benchmark (plain program: it runs whole steps, not micro-loops).
add_executable(bench_step bench_step.cpp)
target_link_libraries(bench_step PRIVATE spmhd_engine spmhd_io)

# Neighbour rebuild phases (sort, permute, tree, queries, merge, halos).
add_executable(bench_neighbours bench_neighbours.cpp)
target_link_libraries(bench_neighbours PRIVATE spmhd_engine spmhd_io spmhd_test_support)

# bench/scaling at its smoke size (tests/bench/test_scaling.py): runs bench_step
# for strong and weak scaling and checks the CSV columns, the spans' order, both
# PNGs and the report. Here, not in tests/, because bench_step exists only
# where this folder is built.
add_test(NAME scaling_script
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/bench/test_scaling.py
                 ${CMAKE_CURRENT_SOURCE_DIR}/scaling ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}
                 ${CMAKE_CURRENT_BINARY_DIR}/scaling-smoke)
set_tests_properties(scaling_script PROPERTIES TIMEOUT 120)

# Substeps of individual timesteps: cost against active share, graph vs barrier.
add_executable(bench_substeps bench_substeps.cpp)
target_link_libraries(bench_substeps PRIVATE spmhd_sedov spmhd_engine spmhd_io)
