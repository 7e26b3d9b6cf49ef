# A project of a robot's own, built against an installed rbpf_explore (tests/install/install_test.sh):
# what a user writes to call the planner from their code.
cmake_minimum_required(VERSION 3.22)
project(rbpf_explore_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(rbpf_explore 0.1 CONFIG REQUIRED)
add_executable(where_next where_next.cpp)
target_link_libraries(where_next PRIVATE rbpf_explore::exploration rbpf_explore::sim)
