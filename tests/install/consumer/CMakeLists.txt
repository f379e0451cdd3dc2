# A project outside swarmnav that uses the installed package: a formation and a slot assignment.
cmake_minimum_required(VERSION 3.24)
project(swarmnav_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(swarmnav 0.1 CONFIG REQUIRED)
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE swarmnav::agent)
