# vibrobed_sim: the physics. No GL, GLFW, ImGui or stb here (STYLE.md).
file(GLOB_RECURSE SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(vibrobed_sim STATIC ${SIM_SOURCES})
target_include_directories(vibrobed_sim PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_options(vibrobed_sim PRIVATE -march=x86-64-v2 -fno-math-errno)
# the AVX-512 pair passes and integration, used only when the CPU has it (sim/dem/contacts_wide.h,
# integrate_wide.h); no FMA, so the results are bit-identical to the scalar and two-lane code
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/dem/contacts_avx512.cpp
                            ${CMAKE_CURRENT_SOURCE_DIR}/dem/integrate_avx512.cpp PROPERTIES
                            COMPILE_OPTIONS "-mavx512f;-mavx512dq;-ffp-contract=off")
target_link_libraries(vibrobed_sim PUBLIC OpenMP::OpenMP_CXX Eigen3::Eigen tomlplusplus::tomlplusplus)
target_compile_definitions(vibrobed_sim PUBLIC VIBROBED_VERSION="${PROJECT_VERSION}"
                           VIBROBED_ASSETS_DIR="${VIBROBED_ASSETS_DIR}")
