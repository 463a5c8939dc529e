cmake_minimum_required(VERSION 3.22)
project(needle_regrasp LANGUAGES CXX)

# Everything comes from Debian 12 packages (scripts/setup.sh); nothing is downloaded here.
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(NR_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(NR_BUILD_TESTS "Build the GoogleTest suites" ON)
option(NR_BUILD_BENCHMARKS "Build the Google Benchmark micro-benchmarks" ON)
option(NR_FUZZ "Build only the libFuzzer targets for the file readers (needs clang)" OFF)

add_compile_options(-Wall -Wextra)
if(NR_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(CLI11 REQUIRED)
find_package(PNG REQUIRED)
find_package(Threads REQUIRED)
find_library(OSMESA_LIBRARY OSMesa REQUIRED)
find_path(OSMESA_INCLUDE_DIR GL/osmesa.h REQUIRED)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)

# The shipped scene and problems are found relative to the source tree unless told otherwise.
add_compile_definitions(NR_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

if(NR_FUZZ)
  # The readers and what they use, nothing else: no MuJoCo, OMPL or GL in the fuzz build.
  set(NR_IO_SOURCES src/io/json_fields.cpp src/io/problem_file.cpp src/io/plan_file.cpp
      src/io/atomic_file.cpp src/kinematics/se3.cpp src/kinematics/psm_kinematics.cpp)
  foreach(target fuzz_problem_file fuzz_plan_file)
    add_executable(${target} tests/fuzz/${target}.cpp ${NR_IO_SOURCES})
    target_include_directories(${target} PRIVATE ${CMAKE_SOURCE_DIR}/src)
    target_compile_options(${target} PRIVATE -g -fsanitize=fuzzer,address,undefined)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_libraries(${target} PRIVATE Eigen3::Eigen nlohmann_json::nlohmann_json)
  endforeach()
  return()
endif()

find_package(mujoco 2.2.2 REQUIRED)
find_package(ompl 1.5 REQUIRED)

add_library(needle_regrasp
  src/kinematics/psm_kinematics.cpp
  src/kinematics/se3.cpp
  src/grasps/grasp_set.cpp
  src/grasps/handoff_rules.cpp
  src/simulation/scene_model.cpp
  src/simulation/scene_query.cpp
  src/rendering/offscreen_renderer.cpp
  src/rendering/png_io.cpp
  src/io/atomic_file.cpp
  src/planning/motion_primitives.cpp
  src/planning/hybrid_state_space.cpp
  src/planning/regrasp_checkers.cpp
  src/planning/regrasp_planner.cpp
  src/planning/hybrid_path_simplifier.cpp
  src/planning/plan_builder.cpp
  src/planning/plan_checker.cpp
  src/planning/problem_states.cpp
  src/planning/problem_generator.cpp
  src/io/json_fields.cpp
  src/io/problem_file.cpp
  src/io/plan_file.cpp
  src/io/report_file.cpp
  src/simulation/executor.cpp
  src/simulation/verifier.cpp
  src/benchmark/bench_runner.cpp
  src/benchmark/bench_report.cpp
)
target_include_directories(needle_regrasp PUBLIC ${CMAKE_SOURCE_DIR}/src ${OMPL_INCLUDE_DIRS}
  ${OSMESA_INCLUDE_DIR})
target_link_libraries(needle_regrasp PUBLIC mujoco::mujoco Eigen3::Eigen nlohmann_json::nlohmann_json
  ${OMPL_LIBRARIES} PNG::PNG ${OSMESA_LIBRARY} Threads::Threads)

add_executable(simulate-and-verify tools/simulate_and_verify.cpp)
target_link_libraries(simulate-and-verify PRIVATE needle_regrasp CLI11::CLI11)

add_executable(regrasp-bench tools/regrasp_bench.cpp)
target_link_libraries(regrasp-bench PRIVATE needle_regrasp CLI11::CLI11)

if(NR_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
