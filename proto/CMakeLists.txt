protobuf_generate_cpp(PROTO_SRCS PROTO_HDRS options.proto case.proto coupling.proto)
add_library(mpsfem_proto STATIC ${PROTO_SRCS} ${PROTO_HDRS})
target_include_directories(mpsfem_proto PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(mpsfem_proto PUBLIC protobuf::libprotobuf)
# Generated code is not ours to lint.
target_compile_options(mpsfem_proto PRIVATE -w)

# docs/case-reference.md, generated from the schema's comments and options; the test
# case_reference_is_current keeps the committed page equal to this one.
add_executable(case_reference case_reference.cpp)
target_link_libraries(case_reference PRIVATE mpsfem_common)
set(MPSFEM_CASE_DESCRIPTORS ${CMAKE_CURRENT_BINARY_DIR}/case.desc)
set(MPSFEM_CASE_REFERENCE ${CMAKE_BINARY_DIR}/docs/case-reference.md CACHE INTERNAL "")
add_custom_command(
  OUTPUT ${MPSFEM_CASE_DESCRIPTORS}
  COMMAND ${Protobuf_PROTOC_EXECUTABLE} --include_source_info --include_imports
          -I${CMAKE_CURRENT_SOURCE_DIR} --descriptor_set_out=${MPSFEM_CASE_DESCRIPTORS} case.proto
  DEPENDS case.proto options.proto
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
add_custom_command(
  OUTPUT ${MPSFEM_CASE_REFERENCE}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/docs
  COMMAND case_reference ${MPSFEM_CASE_DESCRIPTORS} > ${MPSFEM_CASE_REFERENCE}
  DEPENDS case_reference ${MPSFEM_CASE_DESCRIPTORS})
add_custom_target(case_reference_page ALL DEPENDS ${MPSFEM_CASE_REFERENCE})
