find_package(GTest REQUIRED)
include(GoogleTest)

# The unit tests that need only the framework form their own binary, linked with the whole
# framework archive and without the components: it fails to link if the framework uses a
# component. Tests that need a registered component type belong in vibrobed_tests.
set(VIBROBED_FRAMEWORK_TEST_SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_config_loader.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_io_checkpoint.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_io_diff.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_io_fields.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_io_h5.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_schema_extends.cpp)
add_executable(vibrobed_framework_tests ${VIBROBED_FRAMEWORK_TEST_SOURCES})
target_link_libraries(vibrobed_framework_tests PRIVATE "$<LINK_LIBRARY:WHOLE_ARCHIVE,vibrobed_framework>"
  GTest::gtest GTest::gtest_main)
target_compile_definitions(vibrobed_framework_tests PRIVATE VIBROBED_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
gtest_discover_tests(vibrobed_framework_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 LABELS framework)
# And no framework source includes a component header.
add_test(NAME layers.framework_includes_no_component
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/layers/framework_includes_no_component.sh ${CMAKE_SOURCE_DIR})
# And nothing in the repository points to files outside it (a clone anywhere builds and passes).
add_test(NAME layers.self_contained COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/layers/self_contained.sh ${CMAKE_SOURCE_DIR})

# Every other tests/unit/*.cpp and tests/verification/*.cpp file joins one GoogleTest binary
# (tests/hard/*.cpp form their own, labelled "hard": tests/hard/CMakeLists.txt).
file(GLOB_RECURSE VIBROBED_TEST_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/verification/*.cpp)
list(REMOVE_ITEM VIBROBED_TEST_SOURCES ${VIBROBED_FRAMEWORK_TEST_SOURCES})
add_executable(vibrobed_tests ${VIBROBED_TEST_SOURCES})
target_link_libraries(vibrobed_tests PRIVATE "$<LINK_LIBRARY:WHOLE_ARCHIVE,vibrobed_components>" GTest::gtest GTest::gtest_main)
target_compile_definitions(vibrobed_tests PRIVATE
  VIBROBED_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  VIBROBED_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  VIBROBED_BINARY="$<TARGET_FILE:vibrobed>")
add_dependencies(vibrobed_tests vibrobed)
gtest_discover_tests(vibrobed_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

# Command-line tests: run the real binary on small pipelines and check exit codes and output.
file(GLOB VIBROBED_CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.sh)
foreach(script ${VIBROBED_CLI_TESTS})
  get_filename_component(name ${script} NAME_WE)
  add_test(NAME cli.${name} COMMAND bash ${script} $<TARGET_FILE:vibrobed> ${CMAKE_SOURCE_DIR})
  # Exit code 77: the script could not run here (e.g. no working mpirun) and says why.
  set_tests_properties(cli.${name} PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77)
endforeach()

# `cmake --install` into a temporary prefix, then the installed binary on installed pipelines.
add_test(NAME install.prefix COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/install_prefix.sh
  ${CMAKE_COMMAND} ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR})
set_tests_properties(install.prefix PROPERTIES TIMEOUT 300)

# Benchmarks are built but never run by CTest: run them on demand (see README).
file(GLOB VIBROBED_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cpp)
foreach(src ${VIBROBED_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE "$<LINK_LIBRARY:WHOLE_ARCHIVE,vibrobed_components>")
  target_compile_definitions(${name} PRIVATE VIBROBED_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endforeach()

# The hard cases of issue 6 (label "hard").
add_subdirectory(hard)

# The Python package (python/vibrobed) on real outputs of the binary: tests/python/run_tests.sh
# finds an interpreter with h5py, numpy and matplotlib (exit 77, skipped, where there is none).
add_test(NAME python.vibrobed COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/python/run_tests.sh
  $<TARGET_FILE:vibrobed> ${CMAKE_SOURCE_DIR})
set_tests_properties(python.vibrobed PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77 LABELS python)

# A reader of XDMF files built on the XDMF 3 library, which ParaView's Xdmf3 readers are built on
# (tests/cli/particle_xdmf_library.sh); built where libxdmf-dev is installed (packages.txt).
find_path(XDMF3_INCLUDE_DIR XdmfReader.hpp)
find_library(XDMF3_LIBRARY Xdmf PATH_SUFFIXES xdmf/serial)
find_library(XDMF3_CORE_LIBRARY XdmfCore PATH_SUFFIXES xdmf/serial)
find_package(LibXml2 QUIET)
if(XDMF3_INCLUDE_DIR AND XDMF3_LIBRARY AND XDMF3_CORE_LIBRARY AND LibXml2_FOUND)
  add_executable(xdmf_read tools/xdmf_read.cpp)
  target_include_directories(xdmf_read PRIVATE ${XDMF3_INCLUDE_DIR})
  target_link_libraries(xdmf_read PRIVATE ${XDMF3_LIBRARY} ${XDMF3_CORE_LIBRARY} LibXml2::LibXml2)
endif()
