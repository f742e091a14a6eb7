# libFuzzer target of the study loader (config_fuzzer.cc); configured only with
# -DAMBSYNTH_FUZZ=ON (top-level CMakeLists.txt, which also instruments the
# whole build). Run it through scripts/fuzz.sh.
add_executable(config_fuzzer config_fuzzer.cc)
# The fuzzer's own screen of the input (config_fuzzer.cc) parses it with
# yaml-cpp, as the loader does.
target_link_libraries(config_fuzzer PRIVATE ambsynth_core yaml-cpp)
target_compile_definitions(config_fuzzer PRIVATE AMBSYNTH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(config_fuzzer PRIVATE ${AMBSYNTH_WARNINGS})
# libFuzzer's main() and engine; everything else is only instrumented
# (-fsanitize=fuzzer-no-link).
target_link_options(config_fuzzer PRIVATE -fsanitize=fuzzer)
