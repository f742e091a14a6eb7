cmake_minimum_required(VERSION 3.22)
project(ambsynth VERSION 0.1.0 LANGUAGES C CXX)

# ---- Options (all in one place) -------------------------------------------
option(BUILD_TESTING "Build the GoogleTest suites" ON)
option(AMBSYNTH_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(AMBSYNTH_WERROR "Treat warnings as errors" OFF)
option(AMBSYNTH_FUZZ "Instrument everything for libFuzzer + ASan/UBSan and build tests/fuzz (Clang)" OFF)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# ---- Dependencies (Debian packages; see README "Dependencies") --------------
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 CONFIG QUIET)
find_path(CLI11_INCLUDE_DIR CLI/CLI.hpp REQUIRED)
# Spectra (header-only): sparse shift-invert Lanczos for large models' bases.
find_path(SPECTRA_INCLUDE_DIR Spectra/SymGEigsShiftSolver.h REQUIRED)
find_path(LAPACKE_INCLUDE_DIR lapacke.h PATHS /usr/include /usr/include/x86_64-linux-gnu REQUIRED)
find_library(LAPACKE_LIB lapacke REQUIRED)
find_library(OPENBLAS_LIB openblas REQUIRED)
find_path(SUITESPARSE_INCLUDE_DIR umfpack.h PATHS /usr/include/suitesparse REQUIRED)
find_library(UMFPACK_LIB umfpack REQUIRED)
find_library(AMD_LIB amd REQUIRED)
find_library(SUITESPARSECONFIG_LIB suitesparseconfig REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(NLopt REQUIRED)
find_package(Ceres REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
find_package(Threads REQUIRED)
# CVODE (stiff BDF) for the time_simulation analysis (analysis/time_integration.h).
find_package(SUNDIALS REQUIRED)

set(AMBSYNTH_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
    -Wold-style-cast -Wcast-align -Woverloaded-virtual)
if(AMBSYNTH_WERROR)
  list(APPEND AMBSYNTH_WARNINGS -Werror)
endif()

# ---- Fuzzing (tests/fuzz, scripts/fuzz.sh) ---------------------------------
# Before the core library: the compile options apply to the targets created
# after them. Everything is instrumented (fuzzer-no-link: coverage for
# libFuzzer); only config_fuzzer links libFuzzer itself (-fsanitize=fuzzer).
# UBSan aborts on its first report so that libFuzzer records the input.
if(AMBSYNTH_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "AMBSYNTH_FUZZ needs Clang (libFuzzer): configure with CC=clang CXX=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  add_subdirectory(tests/fuzz)
endif()

# ---- Core library ------------------------------------------------------------
file(GLOB_RECURSE AMBSYNTH_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/src/core/*.cc
     ${CMAKE_CURRENT_SOURCE_DIR}/src/linalg/*.cc
     ${CMAKE_CURRENT_SOURCE_DIR}/src/rotor/*.cc
     ${CMAKE_CURRENT_SOURCE_DIR}/src/magnetics/*.cc
     ${CMAKE_CURRENT_SOURCE_DIR}/src/control/*.cc
     ${CMAKE_CURRENT_SOURCE_DIR}/src/system/*.cc
     ${CMAKE_CURRENT_SOURCE_DIR}/src/analysis/*.cc
     ${CMAKE_CURRENT_SOURCE_DIR}/src/study/*.cc
     ${CMAKE_CURRENT_SOURCE_DIR}/src/analyses/*.cc
     ${CMAKE_CURRENT_SOURCE_DIR}/src/report/*.cc
     ${CMAKE_CURRENT_SOURCE_DIR}/src/engine/*.cc)
# Version header: project version and the git revision at configure time.
find_package(Git QUIET)
set(AMBSYNTH_GIT_REVISION "unknown")
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} describe --always --dirty
                  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
                  OUTPUT_VARIABLE git_describe OUTPUT_STRIP_TRAILING_WHITESPACE
                  RESULT_VARIABLE git_result ERROR_QUIET)
  if(git_result EQUAL 0 AND git_describe)
    set(AMBSYNTH_GIT_REVISION "${git_describe}")
  endif()
endif()
set(AMBSYNTH_GENERATED_DIR ${CMAKE_CURRENT_BINARY_DIR}/generated)
configure_file(cmake/version.h.in ${AMBSYNTH_GENERATED_DIR}/ambsynth/version.h @ONLY)
# Text files compiled into the binary, so that it needs no source tree at run
# time: plotly.js (third_party/plotly, vendored from npm) and the reports' own
# JavaScript (src/report/js) for the self-contained HTML reports.
function(ambsynth_embed_text input symbol out_var)
  set(output ${AMBSYNTH_GENERATED_DIR}/${symbol}.cc)
  add_custom_command(
    OUTPUT ${output}
    COMMAND ${CMAKE_COMMAND} -DINPUT=${input} -DOUTPUT=${output} -DSYMBOL=${symbol}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_text.cmake
    DEPENDS ${input} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_text.cmake
    COMMENT "Embedding ${input}"
    VERBATIM)
  set(${out_var} ${output} PARENT_SCOPE)
endfunction()
ambsynth_embed_text(${CMAKE_CURRENT_SOURCE_DIR}/third_party/plotly/plotly.min.js kPlotlyJs
                    AMBSYNTH_PLOTLY_CC)
ambsynth_embed_text(${CMAKE_CURRENT_SOURCE_DIR}/src/report/js/report.js kReportJs
                    AMBSYNTH_REPORT_JS_CC)
ambsynth_embed_text(${CMAKE_CURRENT_SOURCE_DIR}/src/report/js/compare.js kCompareJs
                    AMBSYNTH_COMPARE_JS_CC)
# Each analysis module's figure script src/analyses/NAME/NAME.js, as the
# symbol kModuleJs_NAME (study/analysis_module.h ReportScript).
file(GLOB AMBSYNTH_MODULE_JS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/analyses/*/*.js)
set(AMBSYNTH_MODULE_JS_CC)
foreach(js ${AMBSYNTH_MODULE_JS})
  get_filename_component(module ${js} NAME_WE)
  ambsynth_embed_text(${js} kModuleJs_${module} module_cc)
  list(APPEND AMBSYNTH_MODULE_JS_CC ${module_cc})
endforeach()
add_library(ambsynth_core ${AMBSYNTH_SOURCES} ${AMBSYNTH_PLOTLY_CC} ${AMBSYNTH_REPORT_JS_CC}
                          ${AMBSYNTH_COMPARE_JS_CC} ${AMBSYNTH_MODULE_JS_CC})
add_library(ambsynth::core ALIAS ambsynth_core)
# The root count's inner loop multiplies and divides finite complex numbers
# far from overflow: the textbook formulas, not the Annex G inf/NaN recovery
# calls (src/analysis/stability_count.cc).
# (GCC's flag; clang builds, the fuzz and sanitizer ones, keep the default).
set_source_files_properties(src/analysis/stability_count.cc PROPERTIES COMPILE_OPTIONS
                            "$<$<CXX_COMPILER_ID:GNU>:-fcx-limited-range>")
target_include_directories(ambsynth_core
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${AMBSYNTH_GENERATED_DIR} ${LAPACKE_INCLUDE_DIR}
          ${SUITESPARSE_INCLUDE_DIR} ${SPECTRA_INCLUDE_DIR})
target_link_libraries(ambsynth_core
  PUBLIC Eigen3::Eigen fmt::fmt
  PRIVATE yaml-cpp spdlog::spdlog nlohmann_json::nlohmann_json
          ${UMFPACK_LIB} ${AMD_LIB} ${SUITESPARSECONFIG_LIB} ${LAPACKE_LIB} ${OPENBLAS_LIB}
          SQLite::SQLite3 Threads::Threads NLopt::nlopt Ceres::ceres PkgConfig::IPOPT
          SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared SUNDIALS::sunmatrixdense_shared)
target_compile_options(ambsynth_core PRIVATE ${AMBSYNTH_WARNINGS})
# Eigen must not silently fall back to its own dense eigen-solvers for us; we call LAPACK directly.
target_compile_definitions(ambsynth_core PUBLIC EIGEN_MPL2_ONLY)

# ---- CLI ---------------------------------------------------------------------
add_executable(ambsynth src/cli/main.cc)
target_include_directories(ambsynth PRIVATE ${CLI11_INCLUDE_DIR})
target_link_libraries(ambsynth PRIVATE ambsynth::core nlohmann_json::nlohmann_json spdlog::spdlog)
target_compile_options(ambsynth PRIVATE ${AMBSYNTH_WARNINGS})

# ---- Tests -------------------------------------------------------------------
if(BUILD_TESTING)
  enable_testing()
  add_subdirectory(tests)
endif()
