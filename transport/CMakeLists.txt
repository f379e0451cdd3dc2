# The Bus interface, MemoryBus and the injected channel model: no DDS.
swarmnav_library(swarmnav_transport transport swarmnav_core)

# The Fast DDS bus (transport/dds/): DdsBus over the generated IDL types and the XML QoS profiles.
file(GLOB dds_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/dds/src/*.cpp)
add_library(swarmnav_dds STATIC ${dds_srcs})
target_include_directories(swarmnav_dds PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/dds/include>
                           $<INSTALL_INTERFACE:include>)
target_compile_options(swarmnav_dds PRIVATE ${SWARMNAV_WARNINGS})
target_link_libraries(swarmnav_dds PUBLIC swarmnav_transport swarmnav_idl fastrtps fastcdr PRIVATE spdlog::spdlog fmt::fmt)
# gettid_cache.cpp defines `syscall` for Fast DDS's debug checks (the file says why); nothing of
# ours calls it, so the linker is told to pull it from the archive into every executable.
target_link_options(swarmnav_dds INTERFACE "LINKER:--undefined=syscall")
target_compile_definitions(swarmnav_dds PRIVATE SWARMNAV_PROFILES_DIR="${CMAKE_CURRENT_SOURCE_DIR}/profiles")
swarmnav_install(swarmnav_dds)
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/dds/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
