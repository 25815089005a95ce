# The hard cases of issue 6 (tests/hard/README.md): deliberately difficult scenes that must run
# stably or stop with a clear diagnosis. tests/hard/*.cpp form one GoogleTest binary and
# tests/hard/*.sh run the real binary; all carry the ctest label "hard" (ctest -L hard).
file(GLOB VIBROBED_HARD_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(vibrobed_hard_tests ${VIBROBED_HARD_SOURCES})
target_link_libraries(vibrobed_hard_tests PRIVATE "$<LINK_LIBRARY:WHOLE_ARCHIVE,vibrobed_components>" GTest::gtest GTest::gtest_main)
target_compile_definitions(vibrobed_hard_tests PRIVATE VIBROBED_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
gtest_discover_tests(vibrobed_hard_tests TEST_PREFIX "hard." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120 LABELS hard)

file(GLOB VIBROBED_HARD_SCRIPTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.sh)
foreach(script ${VIBROBED_HARD_SCRIPTS})
  get_filename_component(name ${script} NAME_WE)
  add_test(NAME hard.${name} COMMAND bash ${script} $<TARGET_FILE:vibrobed> ${CMAKE_SOURCE_DIR})
  set_tests_properties(hard.${name} PROPERTIES TIMEOUT 120 LABELS hard)
endforeach()
