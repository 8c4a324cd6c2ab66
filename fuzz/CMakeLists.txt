# Fuzz targets (clang only): configure with CC=clang CXX=clang++ -DMPSFEM_FUZZ=ON; scripts/fuzz.
foreach(target fuzz_case fuzz_envelope)
  add_executable(${target} ${target}.cpp)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
target_link_libraries(fuzz_case PRIVATE mpsfem_common)
target_link_libraries(fuzz_envelope PRIVATE mpsfem_mapping mpsfem_transport)
