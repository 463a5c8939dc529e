// needle_regrasp._core: the C++ layers as a Python module (docs/INTERFACES.md, "Python").
#include "core/input_error.h"
#include "core/run_errors.h"
#include "planning/regrasp_planner.h"
#include "python/py_values.h"
#include "scene/scene_model.h"

PYBIND11_MODULE(_core, m) {
  namespace pyb = pybind11;
  m.doc() = "The planner, the simulator and the verifier of dual-arm needle regrasp";
  // As the tools do at start: OMPL says only warnings, MuJoCo's warnings and errors go to stderr.
  nr::keepOnlyPlannerWarnings();
  nr::sendMujocoWarningsToStderr();
  nr::sendMujocoErrorsToStderr();
  pyb::register_exception<nr::InputError>(m, "InputError", PyExc_ValueError);
  pyb::register_exception<nr::py::NoPlan>(m, "NoPlan");
  pyb::register_exception<nr::py::VerificationFailed>(m, "VerificationFailed");
  // A stop asked for by Ctrl-C (python/py_interrupt.h) is Python's own.
  pyb::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const nr::Interrupted&) {
      PyErr_SetNone(PyExc_KeyboardInterrupt);
    }
  });
  nr::py::bindValues(m);
  nr::py::bindRuns(m);
  nr::py::bindSweep(m);
  nr::py::bindSeeing(m);
}
