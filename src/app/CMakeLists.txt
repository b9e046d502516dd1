# Subcommands, GL context creation, frame loop and image output.
file(GLOB NEBULA_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM NEBULA_APP_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(nebula_app STATIC ${NEBULA_APP_SOURCES})
target_link_libraries(nebula_app PUBLIC nebula_render CLI11::CLI11 OpenEXR::OpenEXR OpenGL::EGL)
target_compile_definitions(nebula_app PUBLIC NEBULA_VERSION="${PROJECT_VERSION}"
    NEBULA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_executable(nebula main.cpp)
target_link_libraries(nebula PRIVATE nebula_app)
# `nebula view`: the X11 window's label font (glXUseXFont, XLoadFont).
find_package(X11 REQUIRED)
target_link_libraries(nebula_app PUBLIC OpenGL::GLX X11::X11)
# `nebula view`'s panel: Dear ImGui from Debian's libimgui-dev (a static library with its
# backends; the OpenGL2 one is used) and the stb it is built against.
find_path(IMGUI_INCLUDE_DIR imgui.h PATH_SUFFIXES imgui REQUIRED)
find_library(IMGUI_LIBRARY NAMES libimgui.a imgui REQUIRED)
find_library(STB_LIBRARY NAMES stb REQUIRED)
target_include_directories(nebula_app SYSTEM PUBLIC ${IMGUI_INCLUDE_DIR})
target_link_libraries(nebula_app PUBLIC ${IMGUI_LIBRARY} ${STB_LIBRARY})
