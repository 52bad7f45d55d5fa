find_package(GTest REQUIRED)
include(GoogleTest)
# One test program per library folder, plus the command-line tests.
# FAISCEAU_DATA and FAISCEAU_BIN let tests find data/ and the executable.
foreach(folder gmap beams visibility render cli)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp)
  if(sources)
    add_executable(test_${folder} ${sources} ${CMAKE_CURRENT_SOURCE_DIR}/support/test_support.cpp)
    target_include_directories(test_${folder} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(test_${folder} PRIVATE faisceau_visibility faisceau_render
      faisceau_beams faisceau_gmap CGAL::CGAL nlohmann_json::nlohmann_json PkgConfig::CAIRO GTest::gtest_main)
    target_compile_definitions(test_${folder} PRIVATE
      FAISCEAU_DATA="${PROJECT_SOURCE_DIR}/data"
      FAISCEAU_BIN="$<TARGET_FILE:faisceau>")
    add_dependencies(test_${folder} faisceau)
    gtest_discover_tests(test_${folder} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
  endif()
endforeach()

# find_package(faisceau) from an installed tree works for a C++ user.
add_test(NAME install_and_find_package
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(install_and_find_package PROPERTIES TIMEOUT 600)

# The inspector page in headless Chromium (tests/render/inspector_smoke.py;
# python3's standard library only). Fails, never skips, without Chromium.
find_package(Python3 COMPONENTS Interpreter)
if(NOT Python3_EXECUTABLE)
  set(Python3_EXECUTABLE python3)  # the test then fails, naming it
endif()
add_test(NAME inspector_smoke
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/render/inspector_smoke.py $<TARGET_FILE:faisceau>)
set_tests_properties(inspector_smoke PROPERTIES TIMEOUT 60)
