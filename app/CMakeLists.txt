# vibrobed executable: CLI (headless runs, verify, bench, piv) and the ImGui GUI.
file(GLOB APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM APP_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(vibrobed_app STATIC ${APP_SOURCES})
target_include_directories(vibrobed_app PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(vibrobed_app PUBLIC vibrobed_render CLI11::CLI11 PkgConfig::IMGUI PkgConfig::GLFW)
add_executable(vibrobed main.cpp)
target_link_libraries(vibrobed PRIVATE vibrobed_app)
