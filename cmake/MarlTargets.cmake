# Compiler settings for the project's own targets (never for third-party code).
add_library(marl_options INTERFACE)
target_compile_options(marl_options INTERFACE -Wall -Wextra -Wpedantic -Werror)
# GCC 12 at -O2/-O3 reports -Wrestrict falsely on std::string concatenation (GCC PR 105329,
# fixed in GCC 13); the diagnostic would otherwise reject correct code.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(marl_options INTERFACE -Wno-restrict)
endif()
# Eigen then asserts (in builds with assertions) when it allocates while a test forbids it.
target_compile_definitions(marl_options INTERFACE EIGEN_RUNTIME_NO_MALLOC)
# Every build is optimised for MARL_ARCH (CMakeLists.txt: this machine by default). Whatever the
# vector width, the project's own floating-point code gives the same bits: no multiply-add is
# fused unless the source says so (-ffp-contract=off) and nothing is reassociated (no fast-math),
# so vectorised loops keep the scalar order. Only Eigen's explicit kernels (network layers) change
# with the architecture: their blocking follows the vector width and they use FMA where it exists.
# docs/design.md, "Builds and determinism".
target_compile_options(marl_options INTERFACE -ffp-contract=off)
if(NOT MARL_ARCH STREQUAL "")
  target_compile_options(marl_options INTERFACE -march=${MARL_ARCH})
endif()
if(MARL_ARCH STREQUAL "native" OR MARL_ARCH MATCHES "v4|avx512|znver4|sapphirerapids|icelake")
  # GCC 12 warns falsely inside its own AVX-512 intrinsic headers when Eigen uses them
  # (GCC PR 105593).
  target_compile_options(marl_options INTERFACE -Wno-maybe-uninitialized)
endif()
if(MARL_SANITIZE)
  set(_marl_san -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  # -O1: unoptimised Eigen is two orders of magnitude slower, too slow for the learning tests;
  # assertions (and Eigen's no-malloc guard) stay on, since the build type is still Debug.
  target_compile_options(marl_options INTERFACE ${_marl_san} -O1)
  target_link_options(marl_options INTERFACE ${_marl_san})
endif()

if(MARL_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "MARL_FUZZ needs clang (libFuzzer); configure with CXX=clang++-14")
  endif()
  # Coverage hooks in every object, so the fuzz targets (linked with -fsanitize=fuzzer) are
  # guided through the library's code; the other programs of the build run unchanged.
  target_compile_options(marl_options INTERFACE -fsanitize=fuzzer-no-link)
endif()

# Components register themselves with static registrar objects beside their implementation.
# A static archive would drop those unreferenced objects, so component modules are OBJECT
# libraries. An OBJECT library's objects reach only the targets that name it directly (not
# through another module), so a program names every module it uses, dependencies included:
#   marl_program(bench_replay marl_nn marl_rl)
# A module left out shows as an undefined symbol at link time, never as a silently missing
# component.
# A program with the render module also needs its video and PNG writers, a module loaded at run
# time (lib/render/media.cpp) that nothing links: the dependency makes building the program
# alone (`--target marl-run`, as scripts/quickstart.sh does) build the writers too.
function(marl_program target)
  target_link_libraries(${target} PRIVATE ${ARGN} marl_cpu marl_core marl_options)
  if("marl_render" IN_LIST ARGN)
    add_dependencies(${target} marl_media)
  endif()
endfunction()

# Every component module, for the programs that offer all of them (marl-run, the tests).
set(MARL_ALL_MODULES marl_nn marl_envs marl_rl marl_team marl_sim marl_render)
