cmake_minimum_required(VERSION 3.25)
project(stigmergy VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(STIGMERGY_WERROR "Treat warnings as errors" OFF)
option(STIGMERGY_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(STIGMERGY_TSAN "Build with ThreadSanitizer (for the parallel reproduce runner)" OFF)
option(STIGMERGY_BUILD_TESTS "Build the test suite" ON)
option(STIGMERGY_BUILD_BENCH "Build the Google Benchmark suite" ON)
option(STIGMERGY_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
option(STIGMERGY_MPI "Build the MPI plugin for sweeps across MPI ranks, when Open MPI is installed" ON)
option(STIGMERGY_BUILD_VIEW "Build stigmergy-view, the window of `stigmergy view` (GLFW, OpenGL 3, Dear ImGui)" ON)
# CI turns it off (the ci preset): every executable's LTO link generates the whole core's code again, and the
# arithmetic is fixed by -ffp-contract=off either way, so the results are the same bits (the pinned hashes).
option(STIGMERGY_LTO "Link Release builds with link-time optimisation" ON)
option(STIGMERGY_BUILD_PYTHON "Build the Python module (python/: pybind11-dev, python3-dev, python3-numpy)" ON)

find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(tomlplusplus REQUIRED)
# Cairo draws the arena snapshots (PNG, SVG, PDF); the test suite reads PNGs back with it too.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)

# Flags every target of ours shares. -ffp-contract=off: no fused multiply-add, so that Debug, Release
# and any -march give the same bits (a determinism requirement, see docs/model.md).
add_library(stigmergy_flags INTERFACE)
target_compile_options(stigmergy_flags INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
  -Wno-sign-conversion -ffp-contract=off)
if(STIGMERGY_WERROR)
  target_compile_options(stigmergy_flags INTERFACE -Werror)
endif()
# GCC 12 warns, at -O3 without LTO, that std::string's operator+ with a short literal may overlap its own
# copy (-Wrestrict, GCC bug 105329, a false positive fixed in GCC 13): off there, so -Werror stays usable.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(stigmergy_flags INTERFACE -Wno-restrict)
endif()
if(STIGMERGY_SANITIZE)
  target_compile_options(stigmergy_flags INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
    -fno-sanitize-recover=all)
  target_link_options(stigmergy_flags INTERFACE -fsanitize=address,undefined)
endif()

if(STIGMERGY_TSAN)
  if(STIGMERGY_SANITIZE)
    message(FATAL_ERROR "ThreadSanitizer cannot be combined with AddressSanitizer: use one preset or the other")
  endif()
  target_compile_options(stigmergy_flags INTERFACE -fsanitize=thread -fno-omit-frame-pointer)
  target_link_options(stigmergy_flags INTERFACE -fsanitize=thread)
endif()

if(STIGMERGY_FUZZ)
  target_compile_options(stigmergy_flags INTERFACE -fsanitize=fuzzer-no-link)
endif()

# Release builds link with link-time optimisation: step()'s stages live in one file each (tracking, gripper,
# cell grid), and LTO inlines them across files into the physics loop (issue 2: speed). The flags that fix the
# arithmetic go to the link too, since with LTO the code is generated there.
if(CMAKE_BUILD_TYPE STREQUAL "Release" AND STIGMERGY_LTO AND NOT STIGMERGY_SANITIZE AND NOT STIGMERGY_FUZZ)
  include(CheckIPOSupported)
  check_ipo_supported(RESULT STIGMERGY_LTO_SUPPORTED OUTPUT STIGMERGY_LTO_MESSAGE LANGUAGES CXX)
  if(STIGMERGY_LTO_SUPPORTED)
    set(CMAKE_INTERPROCEDURAL_OPTIMIZATION ON)
    target_link_options(stigmergy_flags INTERFACE -ffp-contract=off)
  else()
    message(STATUS "No link-time optimisation: ${STIGMERGY_LTO_MESSAGE}")
  endif()
endif()
# Otherwise none anywhere: pybind11_add_module links the Python module with -flto of its own unless this is set
# (in CI, a serial link-time compile for a module only the tests load).
if(NOT CMAKE_INTERPROCEDURAL_OPTIMIZATION)
  set(CMAKE_INTERPROCEDURAL_OPTIMIZATION OFF)
endif()

file(GLOB_RECURSE STIGMERGY_SOURCES CONFIGURE_DEPENDS src/*.cpp)
# src/mpi/ is the MPI plugin, built apart below: the core library never includes mpi.h (STYLE.md).
list(FILTER STIGMERGY_SOURCES EXCLUDE REGEX "/src/mpi/")
# The experiment `stigmergy reproduce` runs, compiled in from its file so that the two never differ.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/data/experiments/paper.toml PAPER_EXPERIMENT_TOML)
configure_file(src/experiment/paper_experiment.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/paper_experiment.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS data/experiments/paper.toml)
add_library(stigmergy_core STATIC ${STIGMERGY_SOURCES} ${CMAKE_CURRENT_BINARY_DIR}/generated/paper_experiment.cpp)
target_include_directories(stigmergy_core PUBLIC include PRIVATE src)
target_link_libraries(stigmergy_core PUBLIC stigmergy_flags fmt::fmt nlohmann_json::nlohmann_json PkgConfig::CAIRO
  PRIVATE tomlplusplus::tomlplusplus)
target_compile_definitions(stigmergy_core PUBLIC STIGMERGY_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  STIGMERGY_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
# The concentration detectors' loops carry `#pragma omp simd reduction`: -fopenmp-simd honours those pragmas
# only (no OpenMP runtime, no threads), so that GCC vectorises a count it leaves scalar otherwise (issue 11).
set_source_files_properties(src/sense/concentration_detectors.cpp PROPERTIES COMPILE_OPTIONS -fopenmp-simd)
# dlopen of the MPI plugin (in libc since glibc 2.34; named for older ones).
target_link_libraries(stigmergy_core PRIVATE ${CMAKE_DL_LIBS})

# The MPI plugin, stigmergy_mpi.so beside the binary: the one file that includes mpi.h and links libmpi. The
# binary loads it with dlopen only when an MPI launcher started it (src/cluster/mpi_job.cpp), so that run,
# bench, the tests and a sweep on one machine never load MPI. Without an MPI library the binary is built all
# the same and says so under mpirun.
# FindMPI's C component wants the C language; the plugin itself is C++ calling MPI's C interface.
# The sanitizer and fuzz presets leave it out (STIGMERGY_MPI=OFF): Open MPI's own leaks and threads are not
# ours to check, and its tests start real mpirun jobs, which the CI's main build runs once.
if(STIGMERGY_MPI)
  enable_language(C)
  find_package(MPI COMPONENTS C)
endif()
if(STIGMERGY_MPI AND MPI_C_FOUND)
  add_library(stigmergy_mpi MODULE src/mpi/mpi_plugin.cpp)
  target_include_directories(stigmergy_mpi PRIVATE src)
  target_link_libraries(stigmergy_mpi PRIVATE stigmergy_flags MPI::MPI_C)
  set_target_properties(stigmergy_mpi PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}
    CXX_VISIBILITY_PRESET hidden)
  find_program(STIGMERGY_MPIEXEC NAMES mpirun mpiexec HINTS ${MPIEXEC_EXECUTABLE})
elseif(STIGMERGY_MPI)
  message(STATUS "No MPI (install libopenmpi-dev): stigmergy is built without its MPI plugin")
endif()

# The Python module (python/) links the engine into a shared object: the engine is then position
# independent. With link-time optimisation the command line's code is generated as before (the linker knows
# it is an executable); -fno-semantic-interposition keeps non-LTO builds from paying for PIC either.
if(STIGMERGY_BUILD_PYTHON)
  # Debian's interpreter by default: its numpy and pandas are apt's (python3-numpy, python3-pandas), while
  # a python3 found first on PATH (pyenv, a virtualenv) may have neither. -DPython_EXECUTABLE=... chooses.
  if(NOT DEFINED CACHE{Python_EXECUTABLE} AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the module is built for")
  endif()
  find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 2.10 CONFIG REQUIRED)
  set_target_properties(stigmergy_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_compile_options(stigmergy_core PRIVATE -fno-semantic-interposition)
endif()

file(GLOB STIGMERGY_APP_SOURCES CONFIGURE_DEPENDS apps/stigmergy/*.cpp)
# The options `stigmergy view` and stigmergy-view both parse (no GL in them): `stigmergy view` checks them
# itself, then execs stigmergy-view. Compiled once for both.
add_library(stigmergy_view_options OBJECT apps/view/options.cpp apps/stigmergy/scenario_options.cpp)
target_include_directories(stigmergy_view_options PRIVATE apps)
target_link_libraries(stigmergy_view_options PRIVATE stigmergy_core CLI11::CLI11)
list(REMOVE_ITEM STIGMERGY_APP_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/apps/stigmergy/scenario_options.cpp)
add_executable(stigmergy ${STIGMERGY_APP_SOURCES} $<TARGET_OBJECTS:stigmergy_view_options>)
target_link_libraries(stigmergy PRIVATE stigmergy_core CLI11::CLI11)
set_target_properties(stigmergy PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
if(TARGET stigmergy_mpi)
  add_dependencies(stigmergy stigmergy_mpi)  # built with the binary, so that mpirun finds it beside it
endif()

# The viewer's model (the live run, the replay record, the script, what to draw): no GL, so that the tests
# link it and run without a display.
file(GLOB STIGMERGY_VIEW_MODEL_SOURCES CONFIGURE_DEPENDS apps/view/model/*.cpp)
add_library(stigmergy_view_model STATIC ${STIGMERGY_VIEW_MODEL_SOURCES})
target_include_directories(stigmergy_view_model PUBLIC apps PRIVATE src)
target_link_libraries(stigmergy_view_model PUBLIC stigmergy_core)

# stigmergy-view: the window. GL, GLFW and Dear ImGui (Debian's libimgui-dev ships the GLFW and OpenGL 3
# backends compiled into libimgui.a) are linked here only.
if(STIGMERGY_BUILD_VIEW)
  find_package(glfw3 3.3 REQUIRED)
  find_package(OpenGL REQUIRED)
  pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
  file(GLOB STIGMERGY_VIEW_SOURCES CONFIGURE_DEPENDS apps/view/gl/*.cpp)
  add_executable(stigmergy-view ${STIGMERGY_VIEW_SOURCES} $<TARGET_OBJECTS:stigmergy_view_options>)
  target_include_directories(stigmergy-view PRIVATE apps src)
  target_link_libraries(stigmergy-view PRIVATE stigmergy_view_model CLI11::CLI11 glfw OpenGL::GL PkgConfig::IMGUI)
  set_target_properties(stigmergy-view PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
endif()

if(STIGMERGY_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  file(GLOB STIGMERGY_TEST_SOURCES CONFIGURE_DEPENDS tests/*.cpp)
  if(STIGMERGY_SANITIZE)
    # `make sanitize` leaves out these files' tests (the Makefile's -E: the behaviour runs, the browser, and what
    # `make tsan` runs); they are built only where they run. Without the window, its tests are empty.
    list(REMOVE_ITEM STIGMERGY_TEST_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/tests/controllers_behaviour_test.cpp
      ${CMAKE_CURRENT_SOURCE_DIR}/tests/report_browser_test.cpp ${CMAKE_CURRENT_SOURCE_DIR}/tests/rank_runner_test.cpp
      ${CMAKE_CURRENT_SOURCE_DIR}/tests/reproduce_resume_test.cpp
      ${CMAKE_CURRENT_SOURCE_DIR}/tests/reproduce_threads_test.cpp
      ${CMAKE_CURRENT_SOURCE_DIR}/tests/step_threads_test.cpp)
    if(NOT STIGMERGY_BUILD_VIEW)
      list(REMOVE_ITEM STIGMERGY_TEST_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/tests/view_window_test.cpp
        ${CMAKE_CURRENT_SOURCE_DIR}/tests/xvfb.cpp)
    endif()
  endif()
  if(STIGMERGY_TSAN)
    # `make tsan` runs only the tests where threads share state (the Makefile's TSAN_TESTS): the files that
    # hold them, and the helpers. The rest, built under ThreadSanitizer, would cost CI minutes and never run.
    set(STIGMERGY_TEST_SOURCES tests/cli.cpp tests/test_world.cpp tests/determinism_test.cpp
      tests/rank_runner_test.cpp tests/reproduce_cli_test.cpp tests/reproduce_resume_test.cpp
      tests/reproduce_threads_test.cpp tests/step_threads_test.cpp tests/swarm_cli_test.cpp
      tests/sweep_cli_test.cpp tests/sweep_shard_test.cpp)
  endif()
  add_executable(stigmergy_tests ${STIGMERGY_TEST_SOURCES})
  target_include_directories(stigmergy_tests PRIVATE src tests)
  # toml++ too: the TOML reader's tests (tests/toml_reader_test.cpp) parse with it.
  target_link_libraries(stigmergy_tests PRIVATE stigmergy_core GTest::gtest GTest::gtest_main tomlplusplus::tomlplusplus)
  if(NOT STIGMERGY_TSAN)  # the ThreadSanitizer suite has no test of the viewer's model
    target_link_libraries(stigmergy_tests PRIVATE stigmergy_view_model)
  endif()
  # The tests' own code is built for a quick build, not for speed (-O1, a third less compile time than -O3):
  # what they test, the core, the command line and the module, is compiled as shipped. The arithmetic is the
  # same at any level (-ffp-contract=off, no fast-math), so the pinned hashes hold.
  if(CMAKE_BUILD_TYPE MATCHES "^(Release|RelWithDebInfo)$")
    set(STIGMERGY_TEST_ONLY_OPTIMISE -O1)
  endif()
  target_compile_options(stigmergy_tests PRIVATE ${STIGMERGY_TEST_ONLY_OPTIMISE})
  target_compile_definitions(stigmergy_tests PRIVATE STIGMERGY_BINARY="$<TARGET_FILE:stigmergy>")
  if(TARGET stigmergy_mpi AND STIGMERGY_MPIEXEC)
    # The MPI tests start the binary under mpirun; without MPI they are skipped, saying why.
    target_compile_definitions(stigmergy_tests PRIVATE STIGMERGY_MPIEXEC="${STIGMERGY_MPIEXEC}")
  endif()
  add_dependencies(stigmergy_tests stigmergy)
  if(STIGMERGY_BUILD_VIEW)
    # The viewer's tests run it under Xvfb with Mesa's software OpenGL (tests/view_test.cpp).
    target_compile_definitions(stigmergy_tests PRIVATE STIGMERGY_VIEW_BINARY="$<TARGET_FILE:stigmergy-view>")
    add_dependencies(stigmergy_tests stigmergy-view)
  endif()
  gtest_discover_tests(stigmergy_tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
    PROPERTIES TIMEOUT 600)
  # The fuzz targets' seed corpora (data/ and fuzz/corpus/, merged from earlier fuzz runs) and every crash a fuzz run ever found, replayed as ordinary tests.
  add_library(stigmergy_fuzz_replay_main OBJECT fuzz/replay_main.cpp)  # compiled once for the five
  target_link_libraries(stigmergy_fuzz_replay_main PRIVATE stigmergy_flags)
  target_compile_options(stigmergy_fuzz_replay_main PRIVATE ${STIGMERGY_TEST_ONLY_OPTIMISE})
  foreach(target scenario network experiment calibration journal)
    add_executable(fuzz_replay_${target} fuzz/${target}_fuzz.cpp $<TARGET_OBJECTS:stigmergy_fuzz_replay_main>)
    target_include_directories(fuzz_replay_${target} PRIVATE src)  # the journal's reader is private
    target_link_libraries(fuzz_replay_${target} PRIVATE stigmergy_core)
    target_compile_options(fuzz_replay_${target} PRIVATE ${STIGMERGY_TEST_ONLY_OPTIMISE})
  endforeach()
  add_test(NAME FuzzReplay.scenario COMMAND fuzz_replay_scenario ${CMAKE_SOURCE_DIR}/data/scenarios
    ${CMAKE_SOURCE_DIR}/fuzz/corpus/scenario    ${CMAKE_SOURCE_DIR}/fuzz/regressions/scenario)
  add_test(NAME FuzzReplay.network COMMAND fuzz_replay_network ${CMAKE_SOURCE_DIR}/data/networks
    ${CMAKE_SOURCE_DIR}/fuzz/corpus/network    ${CMAKE_SOURCE_DIR}/fuzz/regressions/network)
  add_test(NAME FuzzReplay.experiment COMMAND fuzz_replay_experiment ${CMAKE_SOURCE_DIR}/data/experiments
    ${CMAKE_SOURCE_DIR}/fuzz/corpus/experiment ${CMAKE_SOURCE_DIR}/fuzz/regressions/experiment)
  add_test(NAME FuzzReplay.calibration COMMAND fuzz_replay_calibration ${CMAKE_SOURCE_DIR}/data/calibrations
    ${CMAKE_SOURCE_DIR}/fuzz/corpus/calibration ${CMAKE_SOURCE_DIR}/fuzz/regressions/calibration)
  add_test(NAME FuzzReplay.journal COMMAND fuzz_replay_journal
    ${CMAKE_SOURCE_DIR}/fuzz/corpus/journal ${CMAKE_SOURCE_DIR}/fuzz/regressions/journal)
  # portable_exp's table (src/control/exp_table.inc) is what its generator computes from the mathematics.
  if(DEFINED Python_EXECUTABLE)
    set(STIGMERGY_PYTHON3 ${Python_EXECUTABLE})
  else()
    find_program(STIGMERGY_PYTHON3 python3 REQUIRED)
  endif()
  add_test(NAME ExpTable.MatchesItsGenerator COMMAND ${STIGMERGY_PYTHON3} ${CMAKE_SOURCE_DIR}/scripts/exp_table.py
    --check ${CMAKE_SOURCE_DIR}/src/control/exp_table.inc)
endif()

if(STIGMERGY_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  file(GLOB STIGMERGY_BENCH_SOURCES CONFIGURE_DEPENDS bench/*.cpp)
  if(STIGMERGY_BENCH_SOURCES)
    add_executable(stigmergy_bench ${STIGMERGY_BENCH_SOURCES})
    target_include_directories(stigmergy_bench PRIVATE src)
    target_link_libraries(stigmergy_bench PRIVATE stigmergy_core benchmark::benchmark)
  endif()
endif()

if(STIGMERGY_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(STIGMERGY_FUZZ)
  foreach(target scenario network experiment calibration journal)
    add_executable(fuzz_${target} fuzz/${target}_fuzz.cpp)
    target_include_directories(fuzz_${target} PRIVATE src)
    target_link_libraries(fuzz_${target} PRIVATE stigmergy_core)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()
