cmake_minimum_required(VERSION 3.20)
project(spmhd VERSION 0.1.0 LANGUAGES CXX C)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

set(SPMHD_SANITIZE "" CACHE STRING "Sanitizer build: address (ASan+UBSan) or thread (TSan)")
option(SPMHD_NATIVE "Tune for the build machine (-march=native)" ON)

# Warnings on and clean. -fno-math-errno lets loops vectorise without
# -ffast-math, which would drop the NaN checks the engine relies on.
add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
                    -fno-math-errno -fopenmp-simd)
if(SPMHD_NATIVE)
  add_compile_options(-march=native)
endif()
if(SPMHD_SANITIZE STREQUAL "address")
  # vptr is off: oneTBB's flow graph downcasts its internal task types in
  # headers compiled into our objects, which UBSan's vptr check flags.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize=vptr -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
elseif(SPMHD_SANITIZE STREQUAL "thread")
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

find_package(TBB REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(nlohmann_json REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark QUIET)

# physics/: pure per-particle and per-pair code, no project dependencies.
add_library(spmhd_physics INTERFACE)
target_include_directories(spmhd_physics INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(spmhd_physics INTERFACE Eigen3::Eigen)

# engine/: particle store, neighbours, step graph, timestepping, scene.
add_library(spmhd_engine engine/neighbours.cpp engine/neighbour_maintenance.cpp engine/step_graph.cpp
            engine/critical_path.cpp engine/edge_reduction.cpp engine/timers.cpp engine/timestep_bins.cpp engine/timestep_hierarchy.cpp engine/checks.cpp engine/integrator.cpp
            engine/diagnostics.cpp engine/scene_effects.cpp engine/step_plan.cpp engine/simulation.cpp engine/engine_state.cpp
            engine/audit.cpp engine/separation.cpp engine/force_walks/walks_1d.cpp
            engine/force_walks/walks_2d.cpp engine/force_walks/walks_3d.cpp)
target_include_directories(spmhd_engine PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(spmhd_engine PUBLIC spmhd_physics TBB::tbb)

# io/: HDF5 snapshots, CSV logs, JSON summaries and traces.
add_library(spmhd_io io/snapshot.cpp io/atomic_file.cpp io/output_folder.cpp)
target_include_directories(spmhd_io PUBLIC ${PROJECT_SOURCE_DIR} ${HDF5_INCLUDE_DIRS})
target_link_libraries(spmhd_io PUBLIC ${HDF5_C_LIBRARIES} nlohmann_json::nlohmann_json)

# apps/common: the run driver shared by the thin apps (sits above engine and io).
add_library(spmhd_driver apps/common/driver.cpp apps/common/options.cpp apps/common/app_main.cpp apps/common/checkpoint.cpp
            apps/common/run_folder.cpp
            apps/common/tube.cpp apps/common/mhd_options.cpp apps/common/dissipation_options.cpp apps/common/validators.cpp
            apps/common/config_check.cpp apps/common/checks.cpp apps/common/stability.cpp)
target_include_directories(spmhd_driver PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(spmhd_driver PUBLIC spmhd_engine spmhd_io)
target_compile_definitions(spmhd_driver PRIVATE SPMHD_SCRIPTS_DIR="${PROJECT_SOURCE_DIR}/scripts")

# One thin app per problem; its setup and diagnostics live in a library the tests use.
function(spmhd_app app lib)
  add_library(${lib} ${ARGN})
  target_link_libraries(${lib} PUBLIC spmhd_driver)
  string(REPLACE "sph-" "" dir ${app})
  string(REPLACE "-" "_" dir ${dir})
  add_executable(${app} apps/${dir}/main.cpp)
  target_link_libraries(${app} PRIVATE ${lib})
endfunction()
spmhd_app(sph-sod spmhd_sod apps/sod/sod.cpp)
spmhd_app(sph-brio-wu spmhd_brio_wu apps/brio_wu/brio_wu.cpp)
spmhd_app(sph-ryu-jones spmhd_ryu_jones apps/ryu_jones/ryu_jones.cpp)
spmhd_app(sph-alfven-wave spmhd_alfven apps/alfven_wave/alfven_wave.cpp)
spmhd_app(sph-orszag-tang spmhd_orszag_tang apps/orszag_tang/orszag_tang.cpp)
spmhd_app(sph-kelvin-helmholtz spmhd_kelvin_helmholtz apps/kelvin_helmholtz/kelvin_helmholtz.cpp)
spmhd_app(sph-turbulence spmhd_turbulence apps/turbulence/turbulence.cpp)
# The stability suite's own cases (docs/results/stability.md).
spmhd_app(sph-sedov spmhd_sedov apps/sedov/sedov.cpp)
spmhd_app(sph-noh spmhd_noh apps/noh/noh.cpp)
spmhd_app(sph-gresho spmhd_gresho apps/gresho/gresho.cpp)
spmhd_app(sph-field-loop spmhd_field_loop apps/field_loop/field_loop.cpp)
spmhd_app(sph-pairing spmhd_pairing apps/pairing/pairing.cpp)
spmhd_app(sph-mhd-blast spmhd_mhd_blast apps/mhd_blast/mhd_blast.cpp)
spmhd_app(sph-shock-tube spmhd_shock_tube apps/shock_tube/shock_tube.cpp)
spmhd_app(sph-dense-sphere spmhd_dense_sphere apps/dense_sphere/dense_sphere.cpp)
spmhd_app(sph-field-decades spmhd_field_decades apps/field_decades/field_decades.cpp)
# Any problem from an initial-conditions file (a snapshot of any app is one).
spmhd_app(sph-run spmhd_run apps/run/initial_conditions.cpp)

enable_testing()
add_subdirectory(tests)
if(benchmark_FOUND)
  add_subdirectory(bench)
endif()
