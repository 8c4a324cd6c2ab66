protobuf_generate_cpp(PROTO_SRCS PROTO_HDRS case.proto coupling.proto)
add_library(mpsfem_proto STATIC ${PROTO_SRCS} ${PROTO_HDRS})
target_include_directories(mpsfem_proto PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(mpsfem_proto PUBLIC protobuf::libprotobuf)
# Generated code is not ours to lint.
target_compile_options(mpsfem_proto PRIVATE -w)
