spmhd_test(test_physics test_kernels.cpp test_riemann.cpp)
