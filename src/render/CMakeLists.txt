# Everything that touches OSG or GL. Never parses files (that is scene/ and data/).
# One room a concern (core/ volume/ lod/ stream/ sky/): every .cpp below this folder.
file(GLOB_RECURSE NEBULA_RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
file(GLOB_RECURSE NEBULA_SHADER_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/shaders/*.glsl)
set(NEBULA_EMBEDDED_SHADERS_CPP ${CMAKE_CURRENT_BINARY_DIR}/EmbeddedShaders.cpp)
add_custom_command(
    OUTPUT ${NEBULA_EMBEDDED_SHADERS_CPP}
    COMMAND ${CMAKE_COMMAND} -DSHADER_DIR=${PROJECT_SOURCE_DIR}/shaders
            -DOUTPUT=${NEBULA_EMBEDDED_SHADERS_CPP} -P ${PROJECT_SOURCE_DIR}/cmake/EmbedShaders.cmake
    DEPENDS ${NEBULA_SHADER_FILES} ${PROJECT_SOURCE_DIR}/cmake/EmbedShaders.cmake
    COMMENT "Embedding GLSL shaders")
add_library(nebula_render STATIC ${NEBULA_RENDER_SOURCES} ${NEBULA_EMBEDDED_SHADERS_CPP})
target_include_directories(nebula_render PUBLIC ${OPENSCENEGRAPH_INCLUDE_DIRS})
target_link_libraries(nebula_render PUBLIC nebula_scene nebula_data nebula_physics
                      ${OPENSCENEGRAPH_LIBRARIES} OpenGL::GL)
target_compile_definitions(nebula_render PRIVATE
    NEBULA_SOURCE_SHADER_DIR="${PROJECT_SOURCE_DIR}/shaders")
