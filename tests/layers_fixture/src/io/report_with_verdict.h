// A file that breaks the layers on purpose: io may not know the simulation. The layer check
// must refuse this tree (tests/CMakeLists.txt: layers_check_refuses_an_upward_include).
#pragma once
#include "simulation/verifier.h"
