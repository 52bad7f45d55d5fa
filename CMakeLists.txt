cmake_minimum_required(VERSION 3.18)
project(faisceau VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

# Release for users and benchmarks; "Check" for the tests: -O2 with every
# assertion on (no NDEBUG, so CGAL's assertions are live too).
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Release or Check" FORCE)
endif()
# (FORCE: project() has already created these entries, empty.)
set(CMAKE_CXX_FLAGS_CHECK "-O2 -g1" CACHE STRING "Tests: optimised, assertions on" FORCE)
set(CMAKE_EXE_LINKER_FLAGS_CHECK "" CACHE STRING "" FORCE)
set(CMAKE_SHARED_LINKER_FLAGS_CHECK "" CACHE STRING "" FORCE)

option(FAISCEAU_TESTS "Build the GoogleTest suite" OFF)
option(FAISCEAU_BENCH "Build the benchmarks" OFF)

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

# Every dependency is a Debian package (README, "Dependencies").
set(CGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE TRUE)
find_package(CGAL 5.5 REQUIRED)
find_package(glm REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(Threads REQUIRED)
find_package(embree 3 REQUIRED)  # the reference ray tracer's ray caster (render/)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)

add_compile_options(-Wall -Wextra -Wno-unused-parameter)

# One library per folder; dependencies point one way: beams on gmap,
# visibility on beams and gmap, render on gmap, the executable on all.
# faisceau_library(name PUBLIC deps... PRIVATE deps...)
function(faisceau_library name)
  cmake_parse_arguments(LIB "" "" "PUBLIC;PRIVATE" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  if(sources)
    add_library(faisceau_${name} ${sources})
    target_include_directories(faisceau_${name} PUBLIC
      $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:include/faisceau>)
    target_link_libraries(faisceau_${name} PUBLIC ${LIB_PUBLIC} PRIVATE ${LIB_PRIVATE})
  else()  # a folder whose code has not landed yet
    add_library(faisceau_${name} INTERFACE)
    target_include_directories(faisceau_${name} INTERFACE
      $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:include/faisceau>)
    target_link_libraries(faisceau_${name} INTERFACE ${LIB_PUBLIC})
  endif()
  add_library(faisceau::${name} ALIAS faisceau_${name})
  set_target_properties(faisceau_${name} PROPERTIES EXPORT_NAME ${name})
  file(GLOB headers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
  install(FILES ${headers} DESTINATION include/faisceau/${name})
  install(TARGETS faisceau_${name} EXPORT faisceauTargets
    ARCHIVE DESTINATION lib LIBRARY DESTINATION lib)
endfunction()

add_subdirectory(gmap)
add_subdirectory(beams)
add_subdirectory(visibility)
add_subdirectory(render)
add_subdirectory(apps)

if(FAISCEAU_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(FAISCEAU_BENCH OR FAISCEAU_TESTS)  # tests/gmap uses bench/'s G-map clip prototype
  add_subdirectory(bench)
endif()

# find_package(faisceau) for C++ users (README, "Use it as a library").
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/faisceauConfig.cmake.in
  ${CMAKE_BINARY_DIR}/faisceauConfig.cmake
  INSTALL_DESTINATION lib/cmake/faisceau)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/faisceauConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(EXPORT faisceauTargets NAMESPACE faisceau:: DESTINATION lib/cmake/faisceau)
install(FILES ${CMAKE_BINARY_DIR}/faisceauConfig.cmake
  ${CMAKE_BINARY_DIR}/faisceauConfigVersion.cmake DESTINATION lib/cmake/faisceau)

# The user documentation (docs/*.md: scene format, map format, command line).
file(GLOB user_docs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/docs/*.md)
install(FILES ${user_docs} DESTINATION share/doc/faisceau)
