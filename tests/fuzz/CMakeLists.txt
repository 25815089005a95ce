# Fuzz targets (libFuzzer, clang only), built with -DVIBROBED_FUZZ=ON. Not part of CTest's
# default run; see tests/fuzz/README.md.
foreach(target fuzz_pipeline fuzz_packing)
  add_executable(${target} ${target}.cpp)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(${target} PRIVATE "$<LINK_LIBRARY:WHOLE_ARCHIVE,vibrobed_components>")
endforeach()
