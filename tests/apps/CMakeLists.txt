spmhd_test(test_apps test_sod.cpp test_brio_wu.cpp test_orszag_tang.cpp test_alfven_wave.cpp test_ryu_jones.cpp
           test_kelvin_helmholtz.cpp test_config_check.cpp test_turbulence.cpp test_driver.cpp)
target_link_libraries(test_apps PRIVATE spmhd_brio_wu spmhd_orszag_tang spmhd_alfven spmhd_ryu_jones
                      spmhd_kelvin_helmholtz spmhd_turbulence)

add_test(NAME sph_sod_cli
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_cli.sh $<TARGET_FILE:sph-sod>
                 ${PROJECT_SOURCE_DIR}/tests/io/test_yt_open.py ${CMAKE_CURRENT_BINARY_DIR}/cli)
set_tests_properties(sph_sod_cli PROPERTIES TIMEOUT 300)

# A full disk (a 64 KiB tmpfs in a private namespace): exit 4, a message, no crash.
add_test(NAME sph_sod_disk_full
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_disk_full.sh $<TARGET_FILE:sph-sod>
                 ${CMAKE_CURRENT_BINARY_DIR}/disk-full)
set_tests_properties(sph_sod_disk_full PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)

add_test(NAME sph_brio_wu_cli
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_mhd_cli.sh $<TARGET_FILE:sph-brio-wu>
                 ${CMAKE_CURRENT_BINARY_DIR}/mhd-cli)
set_tests_properties(sph_brio_wu_cli PROPERTIES TIMEOUT 300)

# --nu, --zeta, --eta reach the scene where they make sense and are refused elsewhere.
add_test(NAME dissipation_cli
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_dissipation_cli.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}
                 ${CMAKE_CURRENT_BINARY_DIR}/dissipation-cli)
set_tests_properties(dissipation_cli PROPERTIES TIMEOUT 300)

# Bad input in every app exits 2 with a message naming the flag, key or file
# (tests/apps/test_bad_input.sh); one test per app so that ctest -j runs them together.
foreach(app sph-sod sph-brio-wu sph-ryu-jones sph-alfven-wave sph-orszag-tang sph-kelvin-helmholtz
            sph-turbulence sph-sedov sph-noh sph-gresho sph-field-loop sph-pairing sph-mhd-blast
            sph-shock-tube sph-dense-sphere sph-field-decades)
  add_test(NAME bad_input_${app}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_bad_input.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}
                   ${CMAKE_CURRENT_BINARY_DIR}/bad-input-${app} ${app})
  set_tests_properties(bad_input_${app} PROPERTIES TIMEOUT 120)
endforeach()

# Every app reruns bitwise from the config.toml it wrote.
add_test(NAME config_replay COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_config_replay.sh
                                    ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} ${CMAKE_CURRENT_BINARY_DIR}/replay)
set_tests_properties(config_replay PROPERTIES TIMEOUT 300)

# Dissipation switches on Sod and a sound wave (issue 4).
spmhd_test(test_switch_problems test_switches.cpp)

# Dead work: generated from the effects' declarations over every app's default
# scene and every switch (sph-* --describe).
add_test(NAME dead_work_audit COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_dead_work.sh
                                      ${CMAKE_RUNTIME_OUTPUT_DIRECTORY})
set_tests_properties(dead_work_audit PROPERTIES TIMEOUT 300)

# sph-run: bad initial-conditions files refused (exit 2, file, dataset and
# index named), other apps' snapshots run, and sph-sod reproduced from its own
# t = 0 snapshot.
spmhd_test(test_initial_conditions test_initial_conditions.cpp)
target_link_libraries(test_initial_conditions PRIVATE spmhd_run)
add_test(NAME sph_run_cli
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_sph_run.sh $<TARGET_FILE:sph-run>
                 $<TARGET_FILE:sph-sod> $<TARGET_FILE:sph-orszag-tang>
                 ${CMAKE_CURRENT_BINARY_DIR}/sph-run)
set_tests_properties(sph_run_cli PROPERTIES TIMEOUT 300)

# Checkpoints and restarts: bitwise for every app, SIGINT and SIGKILL (issue 9).
add_test(NAME restart_bitwise
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_restart.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}
                 ${PROJECT_SOURCE_DIR}/scripts/compare_checkpoints.py
                 ${CMAKE_CURRENT_BINARY_DIR}/restart)
set_tests_properties(restart_bitwise PROPERTIES TIMEOUT 600)

# Runs never lose a user's files (issue 28): folder locks against a second
# run, --overwrite limited to the manifest, inputs never removed, moved and
# copied folders restart where they lie, other apps' configs refused.
add_test(NAME run_folders
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_run_folders.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}
                 ${PROJECT_SOURCE_DIR}/scripts/compare_checkpoints.py
                 ${CMAKE_CURRENT_BINARY_DIR}/run-folders)
set_tests_properties(run_folders PROPERTIES TIMEOUT 300)

# Checkpoints with a flipped byte: each dataset in turn refused by name, and
# 200 random flips each refused or harmless (the same bits); sph-run --ics
# checks snapshots the same way. Exits 77 without h5py.
add_test(NAME checkpoint_integrity
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_checkpoint_integrity.py
                 ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} ${PROJECT_SOURCE_DIR}/scripts/compare_checkpoints.py
                 ${CMAKE_CURRENT_BINARY_DIR}/checkpoint-integrity 200)
set_tests_properties(checkpoint_integrity PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)

# sph-turbulence's plots: scripts/plot_turbulence.py's SPH projection conserves
# mass and renders a lattice flat and a sinusoidal B_x with the kernel's known
# smoothing, and the script run on a synthetic run folder writes its PNGs and
# recovers a log-normal density PDF's width. Exits 77 without numpy or h5py.
add_test(NAME plot_turbulence
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_plot_turbulence.py)
set_tests_properties(plot_turbulence PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 180)

# The stability suite's cases at CI size (issue 12): Sedov, Noh, Gresho and the
# div B guard rail; scripts/stability_suite.sh runs the apps and writes the table.
spmhd_test(test_stability test_stability.cpp)
target_link_libraries(test_stability PRIVATE spmhd_sedov spmhd_noh spmhd_gresho spmhd_field_loop spmhd_field_decades
                      spmhd_pairing spmhd_mhd_blast spmhd_shock_tube spmhd_dense_sphere)
add_test(NAME guard_rails COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_guard_rails.sh
                                  $<TARGET_FILE:sph-orszag-tang> ${CMAKE_CURRENT_BINARY_DIR}/guard-rails)
set_tests_properties(guard_rails PROPERTIES TIMEOUT 120)
# The suite's runner on two of its cases: runs the apps, reads their stability
# records, writes the table and exits 0 only when every check holds.
add_test(NAME stability_suite_script
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/stability_suite.py
                 --bin ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} --out ${CMAKE_CURRENT_BINARY_DIR}/stability-suite
                 --only noh gresho-cd10 --report ${CMAKE_CURRENT_BINARY_DIR}/stability-suite.md)
set_tests_properties(stability_suite_script PROPERTIES TIMEOUT 300)

# The dynamo study's scripts on inputs with known answers: dynamo_growth.py's
# growth rate, saturation level and time, turbulence_spectra.py's shells.
add_test(NAME dynamo_scripts
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_dynamo_scripts.py)
set_tests_properties(dynamo_scripts PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)

# scripts/orszag_tang_resolution.py: E_mag at a time and N_eff on synthetic runs.
add_test(NAME orszag_tang_resolution_script
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_orszag_tang_resolution.py)
set_tests_properties(orszag_tang_resolution_script PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)
