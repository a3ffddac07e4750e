spmhd_test(test_engine test_neighbours.cpp test_leaf_pairs.cpp test_morton.cpp test_derivatives.cpp test_simulation.cpp test_mhd.cpp test_effects.cpp test_engine_state.cpp
           test_switches.cpp test_physics_checks.cpp test_isothermal.cpp test_separation.cpp
           test_critical_path.cpp test_cleaning_subcycles.cpp test_uninitialised_vector.cpp
           test_edge_reduction.cpp test_huge_page_allocator.cpp test_physical_dissipation.cpp
           test_timestep_bins.cpp test_individual_timesteps.cpp test_step_graph.cpp
           test_lazy_drift.cpp)
