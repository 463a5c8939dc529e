// A pipeline file that names one task's folder: the layers allow pipeline -> tasks, but the
// task folders are named only by the two lists of tasks, so the layer check must refuse this.
#include "tasks/stitch/stitch_goal.h"
