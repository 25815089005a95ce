# 3.24: $<LINK_LIBRARY:WHOLE_ARCHIVE,...> (Debian 12 has 3.25).
cmake_minimum_required(VERSION 3.24)
project(vibrobed VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
add_compile_options(-Wall -Wextra -Wno-unused-parameter)
# An installed binary keeps the run path to libraries outside the default search directories
# (Debian's HDF5 and Open MPI link from /usr/lib/<arch>/hdf5/serial and .../openmpi/lib).
set(CMAKE_INSTALL_RPATH_USE_LINK_PATH ON)

option(VIBROBED_BUILD_TESTS "Build the test suite" ON)
option(VIBROBED_FUZZ "Build the libFuzzer targets (clang)" OFF)
option(VIBROBED_NATIVE "Tune for the build machine (-march=native)" OFF)
if(VIBROBED_NATIVE)
  add_compile_options(-march=native)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(MPI REQUIRED COMPONENTS CXX)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(nlohmann_json 3.9 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(ZLIB REQUIRED)  # PNG compression (components/analysis/image.cpp)
# hypre (Debian libhypre-dev, built on Open MPI): the gas's structured-grid pressure solve
# (components/gas/hypre_pfmg.cpp). Debian ships neither a CMake package nor a pkg-config file.
find_path(HYPRE_INCLUDE_DIR HYPRE_struct_ls.h PATH_SUFFIXES hypre REQUIRED)
find_library(HYPRE_LIBRARY HYPRE REQUIRED)
# valijson is header-only; Debian ships its headers under /usr/include/valijson.
find_path(VALIJSON_INCLUDE_DIR valijson/validator.hpp REQUIRED)

# The schemas are read at run time. A binary looks for them beside itself first
# (<bin>/VIBROBED_SCHEMA_RELATIVE: where `cmake --install` puts them), then in the source tree
# the build recorded (VIBROBED_SCHEMA_DIR), so installed and build-tree binaries both find them
# without configuration; $VIBROBED_SCHEMA_DIR overrides both (framework/config/schema_validation.hpp).
include(GNUInstallDirs)
set(VIBROBED_SCHEMA_DIR "${CMAKE_SOURCE_DIR}/schemas")
set(VIBROBED_INSTALL_DATADIR "${CMAKE_INSTALL_DATADIR}/vibrobed")
file(RELATIVE_PATH VIBROBED_SCHEMA_RELATIVE "/${CMAKE_INSTALL_BINDIR}" "/${VIBROBED_INSTALL_DATADIR}/schemas")

# One library per layer, so the linker enforces that the framework uses no component:
# vibrobed_framework is framework/ (less the command's main), vibrobed_components is components/
# on top of it. Components register themselves (static registrars), so executables link
# vibrobed_components as a whole archive; a framework-only test binary links the whole
# framework archive without it (tests/CMakeLists.txt).
file(GLOB_RECURSE VIBROBED_FRAMEWORK_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/framework/*.cpp)
list(FILTER VIBROBED_FRAMEWORK_SOURCES EXCLUDE REGEX ".*/framework/cli/main\\.cpp$")
file(GLOB_RECURSE VIBROBED_COMPONENT_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/components/*.cpp)

add_library(vibrobed_framework STATIC ${VIBROBED_FRAMEWORK_SOURCES})
target_include_directories(vibrobed_framework PUBLIC ${CMAKE_SOURCE_DIR} ${HDF5_INCLUDE_DIRS} ${VALIJSON_INCLUDE_DIR})
target_compile_definitions(vibrobed_framework PUBLIC VIBROBED_SCHEMA_DIR="${VIBROBED_SCHEMA_DIR}"
  VIBROBED_VERSION="${PROJECT_VERSION}")
target_link_libraries(vibrobed_framework PUBLIC Eigen3::Eigen ${HDF5_C_LIBRARIES} yaml-cpp spdlog::spdlog
  MPI::MPI_CXX OpenMP::OpenMP_CXX nlohmann_json::nlohmann_json CLI11::CLI11)

add_library(vibrobed_components STATIC ${VIBROBED_COMPONENT_SOURCES})
target_link_libraries(vibrobed_components PUBLIC vibrobed_framework ZLIB::ZLIB ${HYPRE_LIBRARY})
target_include_directories(vibrobed_components PRIVATE ${HYPRE_INCLUDE_DIR})

# The SIMD pair kernels (and the gas's momentum rows) pick their instruction set with `#pragma GCC target`, which clang does not
# extend to the intrinsics they inline: give clang the flag per file (the kernels are still chosen
# at run time from what the CPU has). g++ builds are unchanged.
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  set_source_files_properties(components/particles/dem/pair_batch_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2")
  set_source_files_properties(components/particles/dem/pair_batch_avx512.cpp PROPERTIES COMPILE_OPTIONS "-mavx512f")
  set_source_files_properties(components/gas/row_kernels_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2")
  set_source_files_properties(components/gas/row_kernels_avx512.cpp PROPERTIES COMPILE_OPTIONS "-mavx512f")
endif()

# Only the file that resolves the schema directory needs the install layout.
set_source_files_properties(framework/config/schema_validation.cpp PROPERTIES
  COMPILE_DEFINITIONS "VIBROBED_SCHEMA_RELATIVE=\"${VIBROBED_SCHEMA_RELATIVE}\"")

add_executable(vibrobed framework/cli/main.cpp)
target_link_libraries(vibrobed PRIVATE "$<LINK_LIBRARY:WHOLE_ARCHIVE,vibrobed_components>")

# `cmake --install build --prefix P`: P/bin/vibrobed, P/share/vibrobed/{schemas,pipelines} (the
# pipelines with their packings, so an installed pipeline runs as it does in the source tree),
# P/share/vibrobed/python/vibrobed (the Python package, when the tree has one: put
# P/share/vibrobed/python on PYTHONPATH) and the case notes in P/share/doc/vibrobed.
install(TARGETS vibrobed RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY schemas/ DESTINATION ${VIBROBED_INSTALL_DATADIR}/schemas)
install(DIRECTORY pipelines/ DESTINATION ${VIBROBED_INSTALL_DATADIR}/pipelines)
install(DIRECTORY python/vibrobed DESTINATION ${VIBROBED_INSTALL_DATADIR}/python OPTIONAL
  PATTERN __pycache__ EXCLUDE PATTERN "*.pyc" EXCLUDE)
install(FILES README.md docs/CASE.md DESTINATION ${CMAKE_INSTALL_DOCDIR})

if(VIBROBED_FUZZ)
  # Sanitize both libraries so the fuzzers see memory errors anywhere in the readers.
  target_compile_options(vibrobed_framework PRIVATE -fsanitize=fuzzer-no-link,address,undefined)
  target_compile_options(vibrobed_components PRIVATE -fsanitize=fuzzer-no-link,address,undefined)
  add_subdirectory(tests/fuzz)
endif()

if(VIBROBED_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
