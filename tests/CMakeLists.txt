find_package(GTest REQUIRED)
include(GoogleTest)

# Every test binary's main(): each test process works in a folder of its own (test_main.cpp).
add_library(nr_test_main STATIC test_main.cpp)
target_link_libraries(nr_test_main PUBLIC GTest::gtest)

# nr_test(name [layer libraries]): a suite linking the layers it tests (default: all of them),
# so a suite of a lower layer shows that layer stands alone.
function(nr_test name)
  set(libs ${ARGN})
  if(NOT libs)
    set(libs nr_benchmark nr_rendering)
  endif()
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${libs} nr_test_main)
  gtest_discover_tests(${name} WORKING_DIRECTORY ${CMAKE_BINARY_DIR} DISCOVERY_TIMEOUT 60)
endfunction()

nr_test(test_kinematics nr_world)
nr_test(test_scene nr_world)
nr_test(test_rendering nr_rendering)
nr_test(test_grasps nr_core)
nr_test(test_world nr_plan_check)
nr_test(test_core nr_core)
nr_test(test_io nr_task_goals)
nr_test(test_planning)
nr_test(test_execution)
nr_test(test_handoffs)
nr_test(test_stitch)
nr_test(test_suture)
nr_test(test_uncertainty)
nr_test(test_perception nr_perception nr_world)
nr_test(test_thread)

# Every include of src/ points down the layers; and the check does refuse a tree that does not.
add_test(NAME layers_include_graph
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR}/src -P ${CMAKE_SOURCE_DIR}/scripts/check_layers.cmake)
add_test(NAME layers_check_refuses_an_upward_include
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR}/tests/layers_fixture/src
          -P ${CMAKE_SOURCE_DIR}/scripts/check_layers.cmake)
set_tests_properties(layers_check_refuses_an_upward_include PROPERTIES WILL_FAIL TRUE)
# A task's folder is named only by the lists of tasks (adding a task is one folder): the check
# refuses a pipeline file that names one, though the layers let the pipeline use tasks/.
add_test(NAME layers_check_refuses_a_task_folder_named_outside_it
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR}/tests/task_folder_fixture/src
          -P ${CMAKE_SOURCE_DIR}/scripts/check_layers.cmake)
set_tests_properties(layers_check_refuses_a_task_folder_named_outside_it PROPERTIES
  PASS_REGULAR_EXPRESSION "names_the_stitch.cpp: includes \"tasks/stitch/stitch_goal.h\", a task's own folder")

# No function is longer than 80 lines (scripts/test.sh runs the check on src/ and tools/); and the
# check does refuse one that is.
find_program(CLANG_TIDY clang-tidy)
if(CLANG_TIDY)
  add_test(NAME function_size_check_refuses_a_long_function
    COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/function_size.sh ${CMAKE_BINARY_DIR}
            ${CMAKE_SOURCE_DIR}/tests/function_size_fixture/long_function.cpp)
  set_tests_properties(function_size_check_refuses_a_long_function PROPERTIES WILL_FAIL TRUE)
endif()

# The shipped scenes must be what the generator makes from models/.
foreach(pair "default;dual_psm_needle" "pad;suture_pad")
  list(GET pair 0 variant)
  list(GET pair 1 name)
  add_test(NAME scene_${name}_is_generated_from_models
    COMMAND ${CMAKE_COMMAND} -DOUT=${CMAKE_BINARY_DIR}/generated_${name}.xml -DVARIANT=${variant}
            -P ${CMAKE_SOURCE_DIR}/scripts/generate_scene.cmake)
  add_test(NAME scene_${name}_matches_shipped
    COMMAND ${CMAKE_COMMAND} -E compare_files ${CMAKE_BINARY_DIR}/generated_${name}.xml
            ${CMAKE_SOURCE_DIR}/scenes/${name}.xml)
  set_tests_properties(scene_${name}_matches_shipped PROPERTIES
    DEPENDS scene_${name}_is_generated_from_models)
endforeach()

# MuJoCo's own compiler accepts every model and the scene.
find_program(MUJOCO_COMPILE mujoco-compile)
if(MUJOCO_COMPILE)
  foreach(xml scenes/dual_psm_needle.xml scenes/suture_pad.xml models/psm.xml models/needle.xml
              models/endoscope.xml models/tissue_pad.xml)
    string(MAKE_C_IDENTIFIER ${xml} id)
    add_test(NAME mujoco_compile_${id}
      COMMAND ${CMAKE_COMMAND} -E env sh -c "yes | ${MUJOCO_COMPILE} ${CMAKE_SOURCE_DIR}/${xml} ${CMAKE_BINARY_DIR}/${id}.mjb")
    set_tests_properties(mujoco_compile_${id} PROPERTIES PASS_REGULAR_EXPRESSION "Done")
  endforeach()
endif()

if(NR_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(bench_scene_query bench_scene_query.cpp)
  target_link_libraries(bench_scene_query PRIVATE nr_benchmark benchmark::benchmark)
  add_executable(bench_render bench_render.cpp)
  target_link_libraries(bench_render PRIVATE nr_rendering nr_world benchmark::benchmark)
  add_executable(bench_step bench_step.cpp)
  target_link_libraries(bench_step PRIVATE nr_benchmark benchmark::benchmark)
  add_executable(bench_thread bench_thread.cpp)
  target_link_libraries(bench_thread PRIVATE nr_benchmark benchmark::benchmark)
endif()

nr_test(test_tools)
target_compile_definitions(test_tools PRIVATE NR_TOOL_DIR="$<TARGET_FILE_DIR:simulate-and-verify>")
add_dependencies(test_tools simulate-and-verify)

nr_test(test_video)
target_compile_definitions(test_video PRIVATE NR_TOOL_DIR="$<TARGET_FILE_DIR:simulate-and-verify>")
add_dependencies(test_video simulate-and-verify)

nr_test(test_bench)
target_compile_definitions(test_bench PRIVATE NR_TOOL_DIR="$<TARGET_FILE_DIR:regrasp-bench>")
add_dependencies(test_bench regrasp-bench)

nr_test(test_outputs)
target_compile_definitions(test_outputs PRIVATE NR_TOOL_DIR="$<TARGET_FILE_DIR:simulate-and-verify>")
add_dependencies(test_outputs simulate-and-verify)

nr_test(test_bad_inputs)
target_compile_definitions(test_bad_inputs PRIVATE NR_TOOL_DIR="$<TARGET_FILE_DIR:simulate-and-verify>")
add_dependencies(test_bad_inputs simulate-and-verify)

nr_test(test_hostile)
target_compile_definitions(test_hostile PRIVATE NR_TOOL_DIR="$<TARGET_FILE_DIR:simulate-and-verify>")
add_dependencies(test_hostile simulate-and-verify regrasp-bench)

# The install, moved, and the Debian package, unpacked: each runs with the source tree hidden.
# Not under the sanitizers: Python cannot import a module built with them.
if(NOT NR_SANITIZE AND NOT NR_SANITIZE_THREAD AND NR_PYTHON)
  add_test(NAME InstallMovedAndPackaged
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR})
endif()
