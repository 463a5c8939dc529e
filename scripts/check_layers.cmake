# Holds the includes of src/ to the layers of docs/DESIGN.md: a file in a folder may include
# only project headers from the folders its layer stands on, and only the outside libraries
# its layer owns. The CMake targets enforce the same at link time; this catches a header-only
# arrow the linker cannot see. A task's folder (src/tasks/<name>/) is named by nothing outside
# the task folders but the two lists of tasks (tasks/tasks.cpp, tasks/goals.cpp): adding a task
# is one folder and a line in each. Fails (non-zero exit) naming every offending include.
#   cmake -DSRC=path/to/src -P scripts/check_layers.cmake
cmake_minimum_required(VERSION 3.22)
if(NOT DEFINED SRC)
  get_filename_component(SRC "${CMAKE_CURRENT_LIST_DIR}/../src" ABSOLUTE)
endif()

set(core kinematics grasps core)
# Project folders each folder may include, and outside headers (by prefix) it may include.
set(allow_kinematics ${core})
set(allow_grasps ${core})
set(allow_core ${core})
set(allow_io ${core} io)
set(allow_scene ${core} scene)
set(allow_world ${core} scene world)
set(allow_motion ${core} scene world motion)
set(allow_plan_check ${core} scene world motion plan_check)
set(allow_planning ${core} scene world motion planning)
set(allow_simulation ${core} scene simulation)
set(allow_rendering ${core} io scene rendering)
set(allow_perception ${core} io scene simulation rendering perception)
set(allow_thread ${core} scene simulation thread)
set(allow_uncertainty ${core} scene world motion plan_check planning simulation uncertainty)
set(allow_tasks ${core} io scene world motion plan_check planning simulation thread uncertainty
    tasks)
set(allow_pipeline ${core} io scene world motion plan_check planning simulation uncertainty tasks thread
    rendering perception pipeline)
set(allow_benchmark ${core} io scene world motion plan_check planning simulation uncertainty
    tasks thread rendering perception pipeline benchmark)
set(allow_python ${core} io scene world motion plan_check planning simulation uncertainty tasks thread
    rendering perception pipeline benchmark python)
set(ext_io nlohmann/)
set(ext_scene mujoco/)
set(ext_world mujoco/)
set(ext_motion mujoco/)
set(ext_plan_check mujoco/)
set(ext_planning mujoco/ ompl/)
set(ext_simulation mujoco/)
set(ext_thread mujoco/)
set(ext_rendering mujoco/ GL/ png.h)
set(ext_perception mujoco/ opencv2/)
set(ext_tasks mujoco/ ompl/)
set(ext_uncertainty)
set(ext_pipeline mujoco/ ompl/)
set(ext_benchmark mujoco/ ompl/ nlohmann/)
set(ext_python mujoco/ pybind11/)
# Outside headers that only some layers may use; everything else (std, Eigen) is free.
set(policed mujoco/ ompl/ nlohmann/ GL/ png.h CLI/ pybind11/ opencv2/)
set(folders kinematics grasps core io scene world motion plan_check planning simulation thread
    uncertainty tasks rendering perception pipeline benchmark python)

# The files outside the task folders that may name one: the lists of tasks and of their goals.
set(task_lists tasks/tasks.cpp tasks/goals.cpp)

set(bad "")
file(GLOB_RECURSE files RELATIVE "${SRC}" "${SRC}/*.h" "${SRC}/*.cpp")
foreach(f IN LISTS files)
  string(REGEX MATCH "^[^/]+" folder "${f}")
  if(NOT folder IN_LIST folders)
    list(APPEND bad "${f}: folder ${folder} belongs to no layer")
    continue()
  endif()
  file(STRINGS "${SRC}/${f}" lines REGEX "^[ \t]*#[ \t]*include")
  foreach(line IN LISTS lines)
    if(line MATCHES "#[ \t]*include[ \t]*\"([^\"]+)\"")
      set(inc "${CMAKE_MATCH_1}")
      string(REGEX MATCH "^[^/]+" target "${inc}")
      if(NOT inc MATCHES "/" OR NOT target IN_LIST allow_${folder})
        string(REPLACE ";" " " may "${allow_${folder}}")
        list(APPEND bad "${f}: includes \"${inc}\" (layer ${folder} may use: ${may})")
      elseif(inc MATCHES "^tasks/[^/]+/" AND NOT f MATCHES "^tasks/[^/]+/"
             AND NOT f IN_LIST task_lists)
        list(APPEND bad "${f}: includes \"${inc}\", a task's own folder (only the task folders, tasks/tasks.cpp and tasks/goals.cpp name one)")
      endif()
    elseif(line MATCHES "#[ \t]*include[ \t]*<([^>]+)>")
      set(inc "${CMAKE_MATCH_1}")
      foreach(p IN LISTS policed)
        string(FIND "${inc}" "${p}" at)
        if(at EQUAL 0 AND NOT p IN_LIST ext_${folder})
          list(APPEND bad "${f}: includes <${inc}>, which layer ${folder} does not own")
        endif()
      endforeach()
    endif()
  endforeach()
endforeach()

list(LENGTH files n)
if(bad)
  string(REPLACE ";" "\n  " text "${bad}")
  message(FATAL_ERROR "layer check: includes against the layers in ${SRC}:\n  ${text}")
endif()
message(STATUS "layer check: ${n} files in ${SRC}, every include points down")
