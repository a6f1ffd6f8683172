# The ice library: one file per stage of the solver (docs/architecture.md#one-time-step).
set(ICE_SOURCES
    src/bond_kernel.cpp
    src/calibrate.cpp
    src/floes.cpp
    src/integration_kernel.cpp
    src/laws.cpp
    src/neighbours.cpp
    src/parallel.cpp
    src/params.cpp
    src/random_packing.cpp
    src/scenes.cpp
    src/sheet_material.cpp
    src/solver.cpp
    src/solver_bonds.cpp
    src/solver_contacts.cpp
    src/solver_fracture.cpp
    src/solver_particles.cpp
    src/solver_sleep.cpp
    src/water_kernel.cpp)
add_library(ice STATIC ${ICE_SOURCES})
add_library(icedem::ice ALIAS ice)
target_include_directories(ice PUBLIC include)
target_link_libraries(ice PUBLIC Eigen3::Eigen Threads::Threads PRIVATE CGAL::CGAL icedem_warnings)
# The SIMD kernels (bond_kernel.cpp, water_kernel.cpp, integration_kernel.cpp, on
# src/simd_lanes.hpp): sqrt vectorises only without errno (same results, errno untouched); no
# FMA contraction in any clone or with ICEDEM_NATIVE, so every build gives the same bits.
# -Wno-psabi: their lane vectors pass between inlined helpers of one file only.
set_source_files_properties(src/bond_kernel.cpp src/water_kernel.cpp src/integration_kernel.cpp
                            PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-ffp-contract=off;-Wno-psabi")
