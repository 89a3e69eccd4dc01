# Micro-benchmarks: built with the tests, neither installed nor registered
# with ctest (tools/bench runs them).
add_executable(numbench numbench.c)
target_link_libraries(numbench PRIVATE bonepose_prog)
add_executable(chainbench chainbench.c)
target_link_libraries(chainbench PRIVATE bonepose_core)
target_include_directories(chainbench PRIVATE ${PROJECT_SOURCE_DIR}/tests/unit
  ${PROJECT_SOURCE_DIR}/src/lib)
target_compile_definitions(chainbench PRIVATE BP_SRCDATADIR="${PROJECT_SOURCE_DIR}/data")
