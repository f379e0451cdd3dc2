# Process bodies: the launcher, the discovery server, child processes, and the agent and sim
# processes over Fast DDS. The executables are thin mains.
swarmnav_library(swarmnav_process process swarmnav_scenario swarmnav_sim swarmnav_node swarmnav_dds
                 nlohmann_json::nlohmann_json spdlog::spdlog fmt::fmt CLI11::CLI11 Threads::Threads)
foreach(exe agent sim discovery)
  add_executable(swarmnav-${exe} ${exe}_main.cpp)
  target_compile_options(swarmnav-${exe} PRIVATE ${SWARMNAV_WARNINGS})
  target_link_libraries(swarmnav-${exe} PRIVATE swarmnav_process)
endforeach()
install(TARGETS swarmnav-agent swarmnav-sim swarmnav-discovery RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
