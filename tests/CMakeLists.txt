include(GoogleTest)

# The test-only fluid participants: an exact hydrostatic load on the body, and the exact
# potential-flow load of a cylinder accelerating in an unbounded ideal fluid (added mass).
foreach(standin hydrostatic_fluid added_mass_fluid)
  add_executable(${standin} support/${standin}.cpp)
  target_link_libraries(${standin} PRIVATE mpsfem_adapter)
endforeach()

# Labels: `unit` (one module, no process, the whole label in well under 30 s), `integration`
# (real processes: executables, scripts, the coupler on stand-in participants) and `slow` (the
# physics runs against theory and experiment). The physics runs use two OpenMP threads, the
# thread count of this project's 2-core machines and CI, and reserve both cores (PROCESSORS 2),
# so that `ctest -j 2` runs them one at a time; everything else runs on one thread, two at a time.
#
#   mpsfem_test(NAME LABEL label [THREADS n] SOURCES files... [LAUNCHES targets...])
# LAUNCHES names the executables the test starts, so that building the test builds them.
function(mpsfem_test name)
  cmake_parse_arguments(T "" "LABEL;THREADS" "SOURCES;LAUNCHES" ${ARGN})
  if(NOT T_THREADS)
    set(T_THREADS 1)
  endif()
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE GTest::gtest_main mpsfem_scheme mpsfem_adapter mpsfem_rigid
                                        mpsfem_mps mpsfem_fem)
  target_compile_definitions(${name} PRIVATE
    MPSFEM_BIN_DIR="${CMAKE_BINARY_DIR}/bin" MPSFEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(T_LAUNCHES)
    add_dependencies(${name} ${T_LAUNCHES})
  endif()
  # Parameterised tests name their instances; NO_PRETTY_VALUES keeps those names as they are.
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 30 NO_PRETTY_VALUES PROPERTIES
    ENVIRONMENT OMP_NUM_THREADS=${T_THREADS} PROCESSORS ${T_THREADS} LABELS ${T_LABEL})
endfunction()

# A shell-script test: the script gets the build folder and runs the built executables.
function(mpsfem_script_test name script label)
  add_test(NAME ${name} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/integration/${script} ${CMAKE_BINARY_DIR})
  set_tests_properties(${name} PROPERTIES LABELS ${label} ${ARGN})
endfunction()

set(MPSFEM_PROCESSES coupler fluid_mps structure_fem structure_rigid hydrostatic_fluid
                     added_mass_fluid)

mpsfem_test(test_kfbi LABEL unit SOURCES coupler/test_kfbi.cpp)
mpsfem_test(test_time_step LABEL unit SOURCES coupler/test_time_step.cpp)
mpsfem_test(test_acceleration LABEL unit SOURCES coupler/test_acceleration.cpp)
mpsfem_test(test_case_loader LABEL unit SOURCES common/test_case_loader.cpp)
mpsfem_test(test_every_case LABEL unit SOURCES common/test_every_case.cpp)
mpsfem_test(test_full_disk LABEL unit SOURCES common/test_full_disk.cpp)
mpsfem_test(test_tank_motion LABEL unit SOURCES common/test_tank_motion.cpp)
mpsfem_test(test_rigid_body LABEL unit SOURCES structure_rigid/test_rigid_body.cpp)
mpsfem_test(test_mps_operators LABEL unit SOURCES fluid_mps/test_operators.cpp)
mpsfem_test(test_pressure_solver LABEL unit SOURCES fluid_mps/test_pressure_solver.cpp)
mpsfem_test(test_mps_body LABEL unit SOURCES fluid_mps/test_body.cpp)
mpsfem_test(test_outline LABEL unit SOURCES fluid_mps/test_outline.cpp)
mpsfem_test(test_repeat_step LABEL unit THREADS 2 SOURCES fluid_mps/test_repeat_step.cpp)
mpsfem_test(test_relaxation LABEL unit SOURCES fluid_mps/test_relaxation.cpp)
mpsfem_test(test_fem LABEL unit SOURCES structure_fem/test_fem.cpp)
mpsfem_test(test_frame_load LABEL unit SOURCES structure_fem/test_frame_load.cpp)
# The committed case reference is the one the build generates from proto/case.proto.
add_test(NAME case_reference_is_current
         COMMAND sh -c "diff -u \"$0\" \"$1\" || { echo \"docs/case-reference.md is out of date: copy $1 over it\"; exit 1; }"
                 ${PROJECT_SOURCE_DIR}/docs/case-reference.md ${MPSFEM_CASE_REFERENCE})
set_tests_properties(case_reference_is_current PROPERTIES LABELS unit)

mpsfem_test(test_protocol LABEL integration SOURCES coupler/test_protocol.cpp LAUNCHES coupler)
mpsfem_test(test_coupled_standin LABEL integration SOURCES integration/test_coupled_standin.cpp
            LAUNCHES ${MPSFEM_PROCESSES})
mpsfem_test(test_implicit_coupling LABEL integration SOURCES integration/test_implicit_coupling.cpp
            LAUNCHES ${MPSFEM_PROCESSES})
mpsfem_test(test_executables LABEL integration SOURCES integration/test_executables.cpp
            LAUNCHES ${MPSFEM_PROCESSES})
mpsfem_test(test_security LABEL integration SOURCES integration/test_security.cpp
            LAUNCHES ${MPSFEM_PROCESSES})
mpsfem_script_test(run_script_reports_failed_process run_script_fault.sh integration)
mpsfem_script_test(run_script_stops_cleanly_on_sigterm run_script_interrupt.sh integration)
mpsfem_script_test(run_script_finds_cases_and_solvers run_script_lookup.sh integration)
mpsfem_script_test(run_script_runs_across_machines run_across_machines.sh integration)
mpsfem_script_test(guide_commands_run_as_written guide_commands.sh slow)
mpsfem_script_test(validation_tables_are_current validation_tables.sh slow PROCESSORS 2)
mpsfem_script_test(run_script_shows_progress_and_a_summary run_script_progress.sh integration)
mpsfem_script_test(run_script_survives_an_edit_of_itself run_script_edited.sh integration)
mpsfem_script_test(run_script_beside_another_waits_passively run_script_beside_another.sh integration PROCESSORS 2)
mpsfem_script_test(python_participant_matches_structure_rigid python_participant.sh integration PROCESSORS 2)
mpsfem_script_test(full_disk_loses_no_result disk_full.sh integration SKIP_RETURN_CODE 77)
mpsfem_script_test(run_script_names_who_failed_and_leaves_nothing run_script_faults.sh integration)
mpsfem_script_test(results_survive_a_kill_at_any_step kill_at_any_step.sh integration PROCESSORS 2)
mpsfem_script_test(damaged_restart_files_are_passed_over corrupted_restart.sh integration PROCESSORS 2)
mpsfem_script_test(paraview_opens_every_result paraview.sh integration PROCESSORS 2)
mpsfem_script_test(render_draws_the_run_s_snapshots render.sh integration PROCESSORS 2)

mpsfem_test(test_hydrostatic LABEL slow THREADS 2 SOURCES fluid_mps/test_hydrostatic.cpp)
mpsfem_test(test_sloshing LABEL slow THREADS 2 SOURCES fluid_mps/test_sloshing.cpp)
mpsfem_test(test_dam_break LABEL slow THREADS 2 SOURCES fluid_mps/test_dam_break.cpp)
mpsfem_test(test_water_entry LABEL slow THREADS 2 SOURCES integration/test_water_entry.cpp
            LAUNCHES ${MPSFEM_PROCESSES})
mpsfem_test(test_wedge LABEL slow THREADS 2 SOURCES integration/test_wedge.cpp
            LAUNCHES ${MPSFEM_PROCESSES})
mpsfem_test(test_elastic_gate LABEL slow THREADS 2 SOURCES integration/test_elastic_gate.cpp
            LAUNCHES ${MPSFEM_PROCESSES})
mpsfem_test(test_tank_flap LABEL slow THREADS 2 SOURCES integration/test_tank_flap.cpp
            LAUNCHES ${MPSFEM_PROCESSES})
mpsfem_script_test(restart_reproduces_the_uninterrupted_run restart.sh slow PROCESSORS 2)
mpsfem_script_test(ctrl_c_stops_the_run_and_it_resumes run_script_ctrl_c.sh slow PROCESSORS 2)
