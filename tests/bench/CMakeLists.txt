# bench/accuracy-cost on its smoke matrix (every problem at two tiny
# resolutions): the CSV, plots and report exist, errors fall with resolution
# where they must, a rerun reuses every run, and the reading-off helpers
# (cheapest at an accuracy, effective resolution) give hand-computed answers.
add_test(NAME accuracy_cost_script
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_accuracy_cost.py
                 ${PROJECT_SOURCE_DIR}/bench/accuracy-cost ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}
                 ${CMAKE_CURRENT_BINARY_DIR}/accuracy-cost)
set_tests_properties(accuracy_cost_script PROPERTIES TIMEOUT 300)

# bench/stability-map on its smoke grid: the CSV, maps and report exist, every
# cell has a verdict, the Mach 2 hydro tube is stable, a rerun reuses its runs.
add_test(NAME stability_map_script
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_stability_map.py
                 ${PROJECT_SOURCE_DIR}/bench/stability-map ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}
                 ${CMAKE_CURRENT_BINARY_DIR}/stability-map)
set_tests_properties(stability_map_script PROPERTIES TIMEOUT 300)

# bench/timesteps at its smallest (8^3 turbulence, 12^3 Sedov): every run
# reports its bins, and individual steps would never take more updates.
add_test(NAME timesteps_script
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_timesteps.py
                 ${PROJECT_SOURCE_DIR}/bench/timesteps ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}
                 ${CMAKE_CURRENT_BINARY_DIR}/timesteps)
set_tests_properties(timesteps_script PROPERTIES TIMEOUT 300)

# bench/dissipation on its smoke grid: the calibration gives back an explicit
# diffusivity, the schemes' orders are those their terms imply, a rerun reuses.
add_test(NAME dissipation_script
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_dissipation.py
                 ${PROJECT_SOURCE_DIR}/bench/dissipation ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}
                 ${CMAKE_CURRENT_BINARY_DIR}/dissipation)
set_tests_properties(dissipation_script PROPERTIES TIMEOUT 300)
