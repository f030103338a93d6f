# vibrobed_render: draw lists and the OpenGL 3.3 renderer (GLFW or OSMesa context). No ImGui.
file(GLOB RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
file(GLOB SHADER_FILES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/shaders/*.vert ${CMAKE_SOURCE_DIR}/shaders/*.frag)
set(EMBEDDED_SHADERS ${CMAKE_CURRENT_BINARY_DIR}/embedded_shaders.cpp)
add_custom_command(OUTPUT ${EMBEDDED_SHADERS}
  COMMAND ${CMAKE_COMMAND} -DOUT=${EMBEDDED_SHADERS} -DSHADER_DIR=${CMAKE_SOURCE_DIR}/shaders
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_shaders.cmake
  DEPENDS ${SHADER_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/embed_shaders.cmake
  COMMENT "Embedding GLSL shaders")
add_library(vibrobed_render STATIC ${RENDER_SOURCES} ${EMBEDDED_SHADERS})
target_include_directories(vibrobed_render PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(vibrobed_render PUBLIC vibrobed_sim PkgConfig::OSMESA PkgConfig::GLFW PkgConfig::STB)
