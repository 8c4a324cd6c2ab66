add_library(mpsfem_rigid STATIC rigid_body.cpp)
target_link_libraries(mpsfem_rigid PUBLIC mpsfem_common Eigen3::Eigen)

add_executable(structure_rigid main.cpp)
target_link_libraries(structure_rigid PRIVATE mpsfem_rigid mpsfem_adapter)
