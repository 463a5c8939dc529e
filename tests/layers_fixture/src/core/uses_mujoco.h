// Core has no MuJoCo: the layer check must refuse this too.
#pragma once
#include <mujoco/mujoco.h>
