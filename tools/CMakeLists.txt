# The `swarmnav` command line (subcommands listed in src/command.cpp) and the report.
swarmnav_library(swarmnav_tools tools swarmnav_process swarmnav_scenario swarmnav_sim
                 CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt Threads::Threads)
add_executable(swarmnav main.cpp)
target_compile_options(swarmnav PRIVATE ${SWARMNAV_WARNINGS})
target_link_libraries(swarmnav PRIVATE swarmnav_tools)
install(TARGETS swarmnav RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# `swarmnav report`: the HTML/JS/CSS viewer template (tools/report/) is embedded into the binary as
# a generated header (swarmnav/tools/report_assets.hpp), so that a report needs nothing but the
# executable and writes one self-contained file.
file(GLOB report_assets CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/report/*.html
     ${CMAKE_CURRENT_SOURCE_DIR}/report/*.js ${CMAKE_CURRENT_SOURCE_DIR}/report/*.css)
string(REPLACE ";" "|" report_assets_arg "${report_assets}")
set(report_assets_hpp ${CMAKE_CURRENT_BINARY_DIR}/generated/swarmnav/tools/report_assets.hpp)
add_custom_command(OUTPUT ${report_assets_hpp}
  COMMAND ${CMAKE_COMMAND} -DOUT=${report_assets_hpp} -DINPUTS=${report_assets_arg}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/report/embed.cmake
  DEPENDS ${report_assets} ${CMAKE_CURRENT_SOURCE_DIR}/report/embed.cmake
  COMMENT "Embedding the report viewer template" VERBATIM)
target_sources(swarmnav_tools PRIVATE ${report_assets_hpp})
target_include_directories(swarmnav_tools PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
