# libFuzzer targets (RENDEQ_FUZZ=ON, clang only): the scene parser, the OBJ/MTL loader and the
# header of partial renders and checkpoints.
add_executable(fuzz_scene fuzz_scene.cpp)
add_executable(fuzz_obj fuzz_obj.cpp)
add_executable(fuzz_partial fuzz_partial.cpp)
foreach(t fuzz_scene fuzz_obj fuzz_partial)
  target_link_libraries(${t} PRIVATE rendeq_lib)
  target_link_options(${t} PRIVATE -fsanitize=fuzzer)
endforeach()
