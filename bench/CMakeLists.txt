# Whole-step benchmark (plain program: it runs whole steps, not micro-loops).
add_executable(bench_step bench_step.cpp)
target_link_libraries(bench_step PRIVATE spmhd_engine spmhd_io)

# Neighbour rebuild phases (sort, permute, tree, queries, merge, halos).
add_executable(bench_neighbours bench_neighbours.cpp)
target_link_libraries(bench_neighbours PRIVATE spmhd_engine spmhd_io)
