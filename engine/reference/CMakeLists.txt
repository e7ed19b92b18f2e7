# The references: exact solutions (Hasimoto's drag, the two-sphere series, the Ewald-summed
# mobility, the rigid multiblob) and brute-force passes (Eq. 28 and the no-slip rule over
# every pair) that the tests and benchmarks check the engine against (docs/validation.md).
# The program (app/) does not link this library; tests and benchmarks do.
file(GLOB MAGCHAIN_REFERENCE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(magchain_reference STATIC ${MAGCHAIN_REFERENCE_SOURCES})
# The engine's own floating-point options (engine/CMakeLists.txt).
target_compile_options(magchain_reference PRIVATE -fno-math-errno -fno-trapping-math)
target_link_libraries(magchain_reference PUBLIC magchain_engine PRIVATE magchain_warnings)
# GCC 12 at -O1 (the sanitizer builds) takes its own _mm512_undefined_pd, inlined into
# Eigen's AVX-512 transpose in the dense Cholesky of rigid_multiblob.cpp, for a use of an
# uninitialized value (-Wuninitialized, an error with -Werror); that intrinsic returns an
# undefined vector by design. The release build (-O3) does not warn.
set_source_files_properties(rigid_multiblob.cpp PROPERTIES COMPILE_OPTIONS -Wno-uninitialized)
