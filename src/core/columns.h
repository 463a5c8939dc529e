// Owns printing results as a text table from their field table: each column is a field named in
// the table (a number printed at its precision, a text as it is) or a text the struct makes
// (a composite such as "97/100"), with its header and width. The printed tables of the benchmark
// read their numbers through the same tables that write the files.
#pragma once

#include <functional>
#include <iomanip>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include "core/field_table.h"

namespace nr {

template <class R>
struct Column {
  std::string header;
  int width = 10;
  std::string field;  // a field of the table; empty when `text` makes the cell
  int precision = 4;  // a number's digits after the point
  std::function<std::string(const R&)> text;
  bool left = false;
  // A field of the table, right-aligned.
  static Column of(std::string header, int width, std::string field, int precision = 4) {
    Column c;
    c.header = std::move(header);
    c.width = width;
    c.field = std::move(field);
    c.precision = precision;
    return c;
  }
  // A text the struct makes.
  static Column made(std::string header, int width, std::function<std::string(const R&)> text) {
    Column c;
    c.header = std::move(header);
    c.width = width;
    c.text = std::move(text);
    return c;
  }
  Column& leftAligned() {
    left = true;
    return *this;
  }
};

// One cell: the field's value (numbers fixed at the precision, whole numbers as they are).
template <class R>
std::string cellOf(const FieldTable<R>& table, const Column<R>& c, const R& r) {
  if (c.text) return c.text(r);
  const Value v = table.get(r, c.field);
  std::ostringstream s;
  if (const double* d = v.as<double>())
    s << std::fixed << std::setprecision(c.precision) << *d;
  else if (const long long* i = v.as<long long>())
    s << *i;
  else
    s << v.text();
  return s.str();
}

template <class R>
void printHeader(std::ostream& out, const std::vector<Column<R>>& cols) {
  for (const Column<R>& c : cols)
    out << (c.left ? std::left : std::right) << std::setw(c.width) << c.header;
  out << std::right;
}

template <class R>
void printRow(std::ostream& out, const FieldTable<R>& table, const std::vector<Column<R>>& cols,
              const R& r) {
  for (const Column<R>& c : cols)
    out << (c.left ? std::left : std::right) << std::setw(c.width) << cellOf(table, c, r);
  out << std::right;
}

}  // namespace nr
