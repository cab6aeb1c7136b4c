# libFuzzer targets (RENDEQ_FUZZ=ON, clang only): the scene parser, the OBJ/MTL loader, the header of
# partial renders and checkpoints, the PLY/STL/glTF loader and the inputs of `rendeq report`.
add_executable(fuzz_scene fuzz_scene.cpp)
add_executable(fuzz_obj fuzz_obj.cpp)
add_executable(fuzz_partial fuzz_partial.cpp)
add_executable(fuzz_mesh fuzz_mesh.cpp)
# cmd_report.cpp, report_page.cpp and the embedded page are CLI sources (not in rendeq_lib): compiled in.
add_executable(fuzz_report fuzz_report.cpp ${PROJECT_SOURCE_DIR}/src/cli/cmd_report.cpp
  ${PROJECT_SOURCE_DIR}/src/cli/report_page.cpp ${RENDEQ_REPORT_TEMPLATE_CPP})
set_source_files_properties(${RENDEQ_REPORT_TEMPLATE_CPP} PROPERTIES GENERATED TRUE)
add_dependencies(fuzz_report rendeq)  # the rule that writes the page's source is the top directory's
target_include_directories(fuzz_report PRIVATE ${PROJECT_SOURCE_DIR}/src)
foreach(t fuzz_scene fuzz_obj fuzz_partial fuzz_mesh fuzz_report)
  target_link_libraries(${t} PRIVATE rendeq_lib)
  target_link_options(${t} PRIVATE -fsanitize=fuzzer)
endforeach()
