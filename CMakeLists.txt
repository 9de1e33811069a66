cmake_minimum_required(VERSION 3.18)
project(winglbm VERSION 0.1.0 LANGUAGES C CXX)

# ---- options --------------------------------------------------------------------------
option(WINGLBM_NATIVE "Tune for this machine (-march=native); OFF for portable cluster builds" ON)
option(WINGLBM_WERROR "Warnings as errors on winglbm's own code (CI builds)" OFF)
option(WINGLBM_TESTS "Build the test suite" ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# ---- dependencies (all from Debian packages) -------------------------------------------
macro(winglbm_require found what package)
  if(NOT ${found})
    message(FATAL_ERROR "winglbm needs ${what}: install the Debian package '${package}' "
                        "(apt-get install ${package}), or run ./scripts/setup.sh")
  endif()
endmacro()

find_package(MPI COMPONENTS CXX)
winglbm_require(MPI_CXX_FOUND "MPI (OpenMPI)" "libopenmpi-dev openmpi-bin")

set(HDF5_PREFER_PARALLEL ON)
if(EXISTS /usr/bin/h5pcc AND NOT HDF5_C_COMPILER_EXECUTABLE)
  set(HDF5_C_COMPILER_EXECUTABLE /usr/bin/h5pcc)
endif()
find_package(HDF5 COMPONENTS C HL)
winglbm_require(HDF5_FOUND "parallel HDF5" "libhdf5-openmpi-dev")
if(NOT HDF5_IS_PARALLEL)
  message(FATAL_ERROR "winglbm needs the parallel (MPI) build of HDF5, found a serial one: "
                      "apt-get install libhdf5-openmpi-dev")
endif()

find_package(Eigen3 3.3 NO_MODULE QUIET)
winglbm_require(Eigen3_FOUND "Eigen3" "libeigen3-dev")
find_package(toml11 QUIET)
winglbm_require(toml11_FOUND "toml11" "libtoml11-dev")
find_package(CLI11 QUIET)
winglbm_require(CLI11_FOUND "CLI11" "libcli11-dev")

# ---- flags for winglbm's own code --------------------------------------------------------
add_library(winglbm_flags INTERFACE)
target_compile_options(winglbm_flags INTERFACE -Wall -Wextra -Wpedantic -fopenmp-simd)
# The interface's 64-byte node vectors (refinement/node_simd.hpp) go by value between inline
# functions; on a CPU without AVX-512 (e.g. an AVX2 EPYC) GCC notes that the ABI for such
# arguments changed in GCC 4.6 (-Wpsabi). No such value crosses a library's interface, so the
# note says nothing here, and with -Werror it stopped the build on those machines.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(winglbm_flags INTERFACE -Wno-psabi)
endif()
if(WINGLBM_WERROR)
  target_compile_options(winglbm_flags INTERFACE -Werror)
endif()
if(WINGLBM_NATIVE)
  target_compile_options(winglbm_flags INTERFACE -march=native)
endif()

# ---- the modules, one library each, in layer order (docs/design/architecture.md) -----------
# A module sees its own headers and those of the modules it declares, nothing else: each gets
# an include folder of its own, layers/<module>/winglbm/<module> -> include/winglbm/<module>,
# passed on to the modules that depend on it. An include of an undeclared (higher) module
# fails to compile (tests/layers).
function(winglbm_module name)
  cmake_parse_arguments(M "" "" "DEPENDS;EXTERNAL" ${ARGN})
  set(tree ${PROJECT_BINARY_DIR}/layers/${name})
  file(MAKE_DIRECTORY ${tree}/winglbm)
  file(CREATE_LINK ${PROJECT_SOURCE_DIR}/include/winglbm/${name} ${tree}/winglbm/${name} SYMBOLIC)
  list(TRANSFORM M_DEPENDS PREPEND winglbm_)
  file(GLOB sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/${name}/*.cpp)
  if(sources)
    add_library(winglbm_${name} STATIC ${sources})
    target_include_directories(winglbm_${name} PUBLIC ${tree})
    target_link_libraries(winglbm_${name} PUBLIC ${M_DEPENDS} ${M_EXTERNAL} PRIVATE winglbm_flags)
  else()  # header-only
    add_library(winglbm_${name} INTERFACE)
    target_include_directories(winglbm_${name} INTERFACE ${tree})
    target_link_libraries(winglbm_${name} INTERFACE ${M_DEPENDS} ${M_EXTERNAL})
  endif()
endfunction()

winglbm_module(common)
winglbm_module(lattice)
winglbm_module(grid)
winglbm_module(collision DEPENDS lattice)
winglbm_module(kinematics EXTERNAL Eigen3::Eigen)
winglbm_module(body DEPENDS kinematics)
winglbm_module(analysis DEPENDS grid)
winglbm_module(parallel DEPENDS common lattice grid EXTERNAL MPI::MPI_CXX)
winglbm_module(boundary DEPENDS parallel)
winglbm_module(lbm DEPENDS collision boundary parallel)
winglbm_module(refinement DEPENDS lbm)
winglbm_module(ib DEPENDS kinematics parallel)
winglbm_module(io DEPENDS common analysis lbm
               EXTERNAL ${HDF5_C_LIBRARIES} ${HDF5_HL_LIBRARIES} Eigen3::Eigen toml11::toml11)
winglbm_module(app DEPENDS body refinement ib io EXTERNAL CLI11::CLI11)

target_include_directories(winglbm_io SYSTEM PUBLIC ${HDF5_INCLUDE_DIRS})
target_compile_definitions(winglbm_io PUBLIC ${HDF5_DEFINITIONS})
# The code version written into every output file: git describe, refreshed at each build.
set(WINGLBM_VERSION_HEADER ${PROJECT_BINARY_DIR}/generated/winglbm_version.hpp)
add_custom_target(winglbm_version
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${WINGLBM_VERSION_HEADER}
          -DFALLBACK=${PROJECT_VERSION} -P ${PROJECT_SOURCE_DIR}/cmake/version.cmake
  BYPRODUCTS ${WINGLBM_VERSION_HEADER}
  COMMENT "winglbm code version")
add_dependencies(winglbm_io winglbm_version)
target_include_directories(winglbm_io PRIVATE ${PROJECT_BINARY_DIR}/generated)

# Everything below the executable, for the tests.
add_library(winglbm_core INTERFACE)
target_link_libraries(winglbm_core INTERFACE winglbm_app)

add_executable(winglbm src/main.cpp)
target_link_libraries(winglbm PRIVATE winglbm_app winglbm_flags)

# ---- tests -------------------------------------------------------------------------------
if(WINGLBM_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
