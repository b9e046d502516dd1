cmake_minimum_required(VERSION 3.25)
project(nebula_sandbox VERSION 0.1.0 LANGUAGES C CXX)  # C: for FindHDF5

# One library per src/ folder; dependencies point downwards only
# (app -> render -> scene -> data -> physics), enforced by what each library links.
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
    set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
add_compile_options(-Wall -Wextra -Wno-unused-parameter)

find_package(glm REQUIRED)
find_package(OpenSceneGraph 3.6 REQUIRED COMPONENTS osgDB osgViewer osgUtil osgGA)
find_package(OpenEXR 3 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)

option(NEBULA_BUILD_TESTS "Build the test suites" ON)
# libFuzzer targets (tests/fuzz, tools/fuzz): clang only, off so the normal GCC build is unchanged.
option(NEBULA_FUZZ "Build the libFuzzer targets (clang; instruments every library)" OFF)
if(NEBULA_FUZZ)
    if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
        message(FATAL_ERROR "NEBULA_FUZZ=ON needs clang (e.g. CXX=clang++-14 CC=clang-14)")
    endif()
    add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
    add_link_options(-fsanitize=address,undefined)
endif()

add_subdirectory(src/physics)
add_subdirectory(src/data)
add_subdirectory(src/scene)
add_subdirectory(src/render)
add_subdirectory(src/app)

if(NEBULA_BUILD_TESTS)
    enable_testing()
    add_subdirectory(tests)
endif()
if(NEBULA_FUZZ)
    add_subdirectory(tests/fuzz)
endif()
