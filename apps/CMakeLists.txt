file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(faisceau ${sources})
target_link_libraries(faisceau PRIVATE faisceau_visibility faisceau_render
  faisceau_beams faisceau_gmap nlohmann_json::nlohmann_json)
install(TARGETS faisceau RUNTIME DESTINATION bin)
