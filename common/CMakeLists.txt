add_library(mpsfem_common STATIC case_loader.cpp checkpoint.cpp cli.cpp gmsh_mesh.cpp interrupt.cpp output_space.cpp
            polygon.cpp schema_range.cpp snapshots.cpp tank_motion.cpp time_series.cpp)
target_include_directories(mpsfem_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mpsfem_common PUBLIC mpsfem_proto hdf5::hdf5 ${CMAKE_DL_LIBS})

# Gmsh (Debian's libgmsh-dev, no CMake package) reads the structures' section meshes, in a plugin
# beside the executables that gmsh_mesh.cpp loads when a case names a Gmsh file.
find_library(GMSH_LIBRARY gmsh REQUIRED)
add_library(mpsfem_gmsh MODULE gmsh_reader.cpp)
target_include_directories(mpsfem_gmsh PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(mpsfem_gmsh PRIVATE ${GMSH_LIBRARY})
set_target_properties(mpsfem_gmsh PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin
                                             PREFIX "lib")
add_dependencies(mpsfem_common mpsfem_gmsh)
