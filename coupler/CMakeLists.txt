add_library(mpsfem_transport STATIC transport/link.cpp transport/session.cpp
                                    transport/keys.cpp transport/gatekeeper.cpp
                                    transport/finite.cpp)
target_include_directories(mpsfem_transport PUBLIC ${CPPZMQ_INCLUDE_DIR})
target_link_libraries(mpsfem_transport PUBLIC mpsfem_common PkgConfig::ZMQ)

add_library(mpsfem_adapter STATIC adapter/participant.cpp adapter/driver.cpp)
target_link_libraries(mpsfem_adapter PUBLIC mpsfem_transport Threads::Threads)
target_compile_definitions(mpsfem_adapter PRIVATE MPSFEM_VERSION="${PROJECT_VERSION}")

add_library(mpsfem_mapping STATIC mapping/kfbi.cpp)
target_link_libraries(mpsfem_mapping PUBLIC mpsfem_common Eigen3::Eigen)

add_library(mpsfem_acceleration STATIC acceleration/factory.cpp acceleration/constant.cpp
                                       acceleration/aitken.cpp acceleration/iqn_ils.cpp)
target_link_libraries(mpsfem_acceleration PUBLIC mpsfem_common)

add_library(mpsfem_scheme STATIC scheme/coupling_scheme.cpp scheme/explicit_scheme.cpp
                                 scheme/implicit_scheme.cpp scheme/force_balance.cpp)
target_link_libraries(mpsfem_scheme PUBLIC mpsfem_mapping mpsfem_transport mpsfem_acceleration)

add_executable(coupler main.cpp)
target_link_libraries(coupler PRIVATE mpsfem_scheme)
