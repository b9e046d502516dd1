# Pure math: no OSG, no GL. Unit-testable without a context.
file(GLOB NEBULA_PHYSICS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(nebula_physics STATIC ${NEBULA_PHYSICS_SOURCES})
target_include_directories(nebula_physics PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(nebula_physics PUBLIC glm::glm Threads::Threads)
# No fused multiply-add contraction (a*b + c rounded once): the generator's hashes and the
# physics results must be the same bits on every machine and compiler. GCC's C++ default is
# -ffp-contract=fast, harmless so far only because baseline x86-64 has no FMA instruction (it
# fuses on aarch64 or with -march=native); Clang's default is 'on', which fuses within an
# expression. Cross-machine determinism relied on that implicit default; now it is explicit.
# PRIVATE: inline functions of the headers compile with their user's flags (src/data sets the
# same); the renderer's CPU code is left as it was.
target_compile_options(nebula_physics PRIVATE -ffp-contract=off)
