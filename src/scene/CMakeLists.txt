# Scene files (TOML) into validated plain structs, and what a scene needs made before its first
# frame (HII regions, stored star light, emission defaults; cached on disk): no OSG, no GL.
file(GLOB NEBULA_SCENE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(nebula_scene STATIC ${NEBULA_SCENE_SOURCES})
target_link_libraries(nebula_scene PUBLIC nebula_data PRIVATE tomlplusplus::tomlplusplus)
# The HII-region cache writes the version into the files it makes (NebulaFileMetadata::creator).
target_compile_definitions(nebula_scene PRIVATE NEBULA_VERSION="${PROJECT_VERSION}")
