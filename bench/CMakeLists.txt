find_package(benchmark REQUIRED)
# Every bench/<name>_bench.cpp is a Google Benchmark executable in build/bin.
file(GLOB bench_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(src ${bench_srcs})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_compile_options(${name} PRIVATE ${SWARMNAV_WARNINGS})
  target_link_libraries(${name} PRIVATE swarmnav_tools
                        benchmark::benchmark)
endforeach()
