swarmnav_library(swarmnav_tools tools swarmnav_scenario swarmnav_sim swarmnav_agent swarmnav_transport
                 CLI11::CLI11 nlohmann_json::nlohmann_json spdlog::spdlog fmt::fmt Threads::Threads)
# The command files register themselves; link the whole archive so none is dropped.
add_executable(swarmnav main.cpp)
target_compile_options(swarmnav PRIVATE ${SWARMNAV_WARNINGS})
target_link_libraries(swarmnav PRIVATE "$<LINK_LIBRARY:WHOLE_ARCHIVE,swarmnav_tools>")
