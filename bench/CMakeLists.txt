# Whole-step benchmark (plain program: it runs whole steps, not micro-loops).
add_executable(bench_step bench_step.cpp)
target_link_libraries(bench_step PRIVATE spmhd_engine spmhd_io)
