include(GoogleTest)

add_executable(hydrostatic_fluid support/hydrostatic_fluid.cpp)
target_link_libraries(hydrostatic_fluid PRIVATE mpsfem_adapter)

function(mpsfem_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE GTest::gtest_main mpsfem_scheme mpsfem_adapter mpsfem_rigid mpsfem_mps mpsfem_fem)
  target_compile_definitions(${name} PRIVATE
    MPSFEM_BIN_DIR="${CMAKE_BINARY_DIR}/bin" MPSFEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # ctest runs two tests at a time on two cores: one OpenMP thread each.
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 30 PROPERTIES ENVIRONMENT OMP_NUM_THREADS=1)
endfunction()

mpsfem_test(test_kfbi coupler/test_kfbi.cpp)
mpsfem_test(test_case_loader common/test_case_loader.cpp)
mpsfem_test(test_protocol coupler/test_protocol.cpp)
mpsfem_test(test_rigid_body structure_rigid/test_rigid_body.cpp)
mpsfem_test(test_mps_operators fluid_mps/test_operators.cpp)
mpsfem_test(test_pressure_solver fluid_mps/test_pressure_solver.cpp)
mpsfem_test(test_hydrostatic fluid_mps/test_hydrostatic.cpp)
mpsfem_test(test_dam_break fluid_mps/test_dam_break.cpp)
mpsfem_test(test_mps_body fluid_mps/test_body.cpp)
mpsfem_test(test_fem structure_fem/test_fem.cpp)
mpsfem_test(test_coupled_standin integration/test_coupled_standin.cpp)
add_dependencies(test_coupled_standin coupler structure_rigid hydrostatic_fluid)
mpsfem_test(test_water_entry integration/test_water_entry.cpp)
add_dependencies(test_water_entry coupler structure_rigid structure_fem fluid_mps)

add_test(NAME run_script_reports_failed_process
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/integration/run_script_fault.sh ${CMAKE_BINARY_DIR})
add_test(NAME run_script_stops_cleanly_on_sigterm
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/integration/run_script_interrupt.sh ${CMAKE_BINARY_DIR})
add_test(NAME restart_reproduces_the_uninterrupted_run
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/integration/restart.sh ${CMAKE_BINARY_DIR})
mpsfem_test(test_elastic_gate integration/test_elastic_gate.cpp)
add_dependencies(test_elastic_gate coupler structure_fem fluid_mps)
