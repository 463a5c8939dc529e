// Owns the contact sheet: pictures laid out in a grid, row by row, on a dark ground.
#pragma once

#include <vector>

#include "rendering/png_io.h"

namespace nr {

// All cells must have one size; throws std::invalid_argument otherwise or when empty.
Image contactSheet(const std::vector<Image>& cells, int columns, int gap = 6);

}  // namespace nr
