# Fuzz targets (clang only): configure with CC=clang CXX=clang++ -DMPSFEM_FUZZ=ON; scripts/fuzz.
# The project's libraries are instrumented too (the top-level CMakeLists.txt).
foreach(target fuzz_case fuzz_envelope fuzz_restart fuzz_shape)
  add_executable(${target} ${target}.cpp)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
target_link_libraries(fuzz_case PRIVATE mpsfem_common)
target_link_libraries(fuzz_envelope PRIVATE mpsfem_mapping mpsfem_transport)
target_link_libraries(fuzz_restart PRIVATE mpsfem_mps mpsfem_fem mpsfem_rigid)
target_link_libraries(fuzz_shape PRIVATE mpsfem_mps mpsfem_rigid)
