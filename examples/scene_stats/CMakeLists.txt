# A C++ program using faisceau as an installed library (README, "Use it as a library").
cmake_minimum_required(VERSION 3.18)
project(scene_stats LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(faisceau REQUIRED)
add_executable(scene_stats main.cpp)
target_link_libraries(scene_stats PRIVATE faisceau::gmap)
