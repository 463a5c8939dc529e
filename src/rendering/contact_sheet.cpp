#include "rendering/contact_sheet.h"

#include <algorithm>
#include <stdexcept>

namespace nr {

Image contactSheet(const std::vector<Image>& cells, int columns, int gap) {
  if (cells.empty()) throw std::invalid_argument("a contact sheet needs at least one picture");
  if (columns < 1) throw std::invalid_argument("a contact sheet needs at least one column");
  const int w = cells[0].width, h = cells[0].height;
  for (const Image& c : cells)
    if (c.width != w || c.height != h)
      throw std::invalid_argument("the pictures of a contact sheet must have one size");
  const int n = static_cast<int>(cells.size());
  const int cols = std::min(columns, n), rows = (n + cols - 1) / cols;
  Image sheet;
  sheet.width = cols * w + (cols + 1) * gap;
  sheet.height = rows * h + (rows + 1) * gap;
  sheet.rgb.assign(static_cast<size_t>(sheet.width) * static_cast<size_t>(sheet.height) * 3, 24);
  for (int i = 0; i < n; ++i) {
    const int x0 = gap + (i % cols) * (w + gap), y0 = gap + (i / cols) * (h + gap);
    for (int y = 0; y < h; ++y)
      std::copy_n(
          cells[static_cast<size_t>(i)].pixel(0, y), static_cast<size_t>(w) * 3,
          sheet.rgb.data() + 3 * (static_cast<size_t>(y0 + y) * static_cast<size_t>(sheet.width) +
                                  static_cast<size_t>(x0)));
  }
  return sheet;
}

}  // namespace nr
