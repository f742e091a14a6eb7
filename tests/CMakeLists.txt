find_package(GTest REQUIRED)
include(GoogleTest)

add_library(ambsynth_testutil STATIC testutil/testutil.cc)
target_include_directories(ambsynth_testutil PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ambsynth_testutil PUBLIC ambsynth::core GTest::gtest)
target_compile_definitions(ambsynth_testutil PUBLIC
  AMBSYNTH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  AMBSYNTH_CLI="$<TARGET_FILE:ambsynth>")

# Test tiers (CTest labels), one per test:
#   fast         unit and small-model tests; the whole tier runs in well under a
#                minute (ctest -L fast)
#   slow         the flywheel studies, fits, kills, interrupts and resumes of
#                sweeps (a few minutes)
#   codesign     the flywheel co-design at CI resolution (a third of the suite's
#                time on its own)
#   integration  the nightly-script and SciPy checks, with the finer labels
#   browser      the headless-Chromium report test (also `integration`)
#   benchmark    the benchmark smoke runs (also `integration`)
# e.g. `ctest -LE 'codesign|browser'` for a quick full-physics pass.
# The test files of the slow and codesign tiers, per layer:
set(AMBSYNTH_SLOW_TESTS
    analysis/flywheel_baseline_test.cc analysis/flywheel137_test.cc analysis/analytic_test.cc
    analysis/seed_models_test.cc analysis/stability_count_flywheel_test.cc
    analyses/flywheel_step_load_test.cc
    analyses/flywheel_runup_test.cc
    study/export_test.cc
    report/report_test.cc
    engine/fit_flywheel_test.cc engine/rootlocus_test.cc
    engine/sweep_test.cc engine/cache_test.cc engine/resume_guard_test.cc
    study/blas_threads_test.cc)
set(AMBSYNTH_CODESIGN_TESTS engine/codesign_test.cc)

# One executable per layer and tier.
foreach(layer core rotor magnetics control system analysis study analyses report engine)
  file(GLOB layer_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/*_test.cc)
  set(fast_tests)
  set(slow_tests)
  set(codesign_tests)
  foreach(f ${layer_tests})
    file(RELATIVE_PATH rel ${CMAKE_CURRENT_SOURCE_DIR} ${f})
    if(rel IN_LIST AMBSYNTH_SLOW_TESTS)
      list(APPEND slow_tests ${f})
    elseif(rel IN_LIST AMBSYNTH_CODESIGN_TESTS)
      list(APPEND codesign_tests ${f})
    else()
      list(APPEND fast_tests ${f})
    endif()
  endforeach()
  foreach(tier fast slow codesign)
    if(tier STREQUAL "fast")
      set(target ${layer}_tests)
    else()
      set(target ${layer}_${tier}_tests)
    endif()
    set(sources ${${tier}_tests})
    if(sources)
      add_executable(${target} ${sources})
      target_link_libraries(${target} PRIVATE ambsynth_testutil GTest::gtest_main nlohmann_json::nlohmann_json)
      target_compile_options(${target} PRIVATE ${AMBSYNTH_WARNINGS})
      add_dependencies(${target} ambsynth)
      gtest_discover_tests(${target} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60
                           PROPERTIES LABELS ${tier})
    endif()
  endforeach()
endforeach()

if(AMBSYNTH_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(bench_campbell benchmarks/bench_campbell.cc)
  target_link_libraries(bench_campbell PRIVATE ambsynth::core benchmark::benchmark)
  target_compile_definitions(bench_campbell PRIVATE AMBSYNTH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # Smoke run so the benchmark cannot rot; no time is asserted.
  add_test(NAME benchmark_smoke.campbell COMMAND bench_campbell --benchmark_filter=Campbell)
  set_tests_properties(benchmark_smoke.campbell PROPERTIES LABELS "integration;benchmark")
  add_executable(bench_closed_loop benchmarks/bench_closed_loop.cc)
  target_link_libraries(bench_closed_loop PRIVATE ambsynth::core benchmark::benchmark)
  target_compile_definitions(bench_closed_loop PRIVATE AMBSYNTH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_test(NAME benchmark_smoke.closed_loop COMMAND bench_closed_loop --benchmark_filter=Tool_vs_Dense)
  set_tests_properties(benchmark_smoke.closed_loop PROPERTIES LABELS "integration;benchmark")
  add_executable(bench_sweep benchmarks/bench_sweep.cc)
  target_link_libraries(bench_sweep PRIVATE ambsynth::core benchmark::benchmark)
  target_compile_definitions(bench_sweep PRIVATE AMBSYNTH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_executable(bench_verdict benchmarks/bench_verdict.cc)
  target_link_libraries(bench_verdict PRIVATE ambsynth::core benchmark::benchmark)
  target_compile_definitions(bench_verdict PRIVATE AMBSYNTH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_test(NAME benchmark_smoke.verdict COMMAND bench_verdict --benchmark_filter=Isolated)
  set_tests_properties(benchmark_smoke.verdict PROPERTIES LABELS "integration;benchmark")
  add_executable(verdict_agreement benchmarks/verdict_agreement.cc)
  target_include_directories(verdict_agreement PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(verdict_agreement PRIVATE ambsynth::core)
  target_compile_definitions(verdict_agreement PRIVATE AMBSYNTH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_executable(bench_harmonic benchmarks/bench_harmonic.cc)
  target_link_libraries(bench_harmonic PRIVATE ambsynth::core benchmark::benchmark)
  target_compile_definitions(bench_harmonic PRIVATE AMBSYNTH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# Browser check of the HTML reports (tests/browser): renders the flywheel
# baseline report, a sweep report and a comparison in headless Chromium.
# Skipped (exit 77) only when chromium, node or playwright-core is missing.
add_test(NAME report_browser
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/browser/run_browser_test.sh
                 $<TARGET_FILE:ambsynth> ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/test-artifacts)
set_tests_properties(report_browser PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300
                     LABELS "integration;browser")

# scripts/nightly.sh: unchanged model passes, a worse controller fails with
# the regression named (tests/scripts/nightly_test.sh).
add_test(NAME nightly_script
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/nightly_test.sh ${PROJECT_SOURCE_DIR}
                 $<TARGET_FILE:ambsynth>)
set_tests_properties(nightly_script PROPERTIES TIMEOUT 300 LABELS integration)

# A generated 20,380-DOF model through the sparse modal basis
# (tests/scripts/large_model_test.sh).
add_test(NAME large_model
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/large_model_test.sh ${PROJECT_SOURCE_DIR}
                 $<TARGET_FILE:ambsynth>)
set_tests_properties(large_model PROPERTIES TIMEOUT 300 LABELS integration)

# The flagship's verdict checked by an independent tool: SciPy's eigenvalues of
# the exported analysed model (tests/scripts/export_scipy_test.sh).
add_test(NAME export_scipy
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/export_scipy_test.sh ${PROJECT_SOURCE_DIR}
                 $<TARGET_FILE:ambsynth>)
set_tests_properties(export_scipy PROPERTIES TIMEOUT 300 LABELS integration)
