# Volumes, generator, catalogues and file formats (HDF5 nebula files, EXR scattering tables):
# no OSG, no GL.
file(GLOB NEBULA_DATA_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(nebula_data STATIC ${NEBULA_DATA_SOURCES})
target_link_libraries(nebula_data PUBLIC nebula_physics PRIVATE ${HDF5_C_LIBRARIES} OpenEXR::OpenEXR)
target_include_directories(nebula_data PRIVATE ${HDF5_C_INCLUDE_DIRS})
# No fused multiply-add contraction, as nebula_physics (src/physics/CMakeLists.txt says why):
# the generator's hashes must be the same bits on every machine and compiler.
target_compile_options(nebula_data PRIVATE -ffp-contract=off)
# The photographs' pixels (data/PngImage.h) are decoded with libpng directly: src/data has no OSG.
find_package(PNG REQUIRED)
target_link_libraries(nebula_data PRIVATE PNG::PNG)
