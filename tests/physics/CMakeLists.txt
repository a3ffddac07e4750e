spmhd_test(test_physics test_kernels.cpp test_riemann.cpp test_switch_odes.cpp test_forcing.cpp
           test_density.cpp test_sedov_taylor.cpp test_gradients.cpp test_keep_where.cpp)
