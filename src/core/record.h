// Owns the plain shape every result takes on its way out of the C++ layers: a record, named
// values in order, each null, a flag, a whole number, a number, a text, a list of values or a
// record. The JSON writers (io), the Python dicts (python) and the printed tables read records;
// the field tables (core/field_table.h) make them from result structs and read them back, so
// that a result's fields are named in one place.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace nr {

struct Value;
using ValueList = std::vector<Value>;
using Record = std::vector<std::pair<std::string, Value>>;

struct Value {
  enum class Kind { kNull, kFlag, kWhole, kNumber, kText, kList, kRecord };

  Value() = default;
  Value(bool x) : kind_(Kind::kFlag), flag_(x) {}                                     // NOLINT
  Value(int x) : kind_(Kind::kWhole), whole_(x) {}                                    // NOLINT
  Value(long x) : kind_(Kind::kWhole), whole_(x) {}                                   // NOLINT
  Value(long long x) : kind_(Kind::kWhole), whole_(x) {}                              // NOLINT
  Value(unsigned x) : kind_(Kind::kWhole), whole_(x) {}                               // NOLINT
  Value(unsigned long x) : kind_(Kind::kWhole), whole_(static_cast<long long>(x)) {}  // NOLINT
  Value(double x) : kind_(Kind::kNumber), number_(x) {}                               // NOLINT
  Value(const char* x) : kind_(Kind::kText), text_(x) {}                              // NOLINT
  Value(std::string x) : kind_(Kind::kText), text_(std::move(x)) {}                   // NOLINT
  Value(ValueList x) : kind_(Kind::kList), list_(std::move(x)) {}                     // NOLINT
  Value(Record x) : kind_(Kind::kRecord), record_(std::move(x)) {}                    // NOLINT

  Kind kind() const { return kind_; }
  bool isNull() const { return kind_ == Kind::kNull; }
  // The value as that type; null when it is of another kind.
  template <class T>
  const T* as() const;
  // A number, whole or not, as a double (NaN for null: a quantity not measured).
  double number() const;
  // A whole number (a double is truncated); 0 for anything else.
  long long whole() const;
  bool flag() const;
  const std::string& text() const { return text_; }
  const ValueList& list() const { return list_; }
  const Record& record() const { return record_; }

 private:
  // One field per kind rather than a variant: GCC 12 warns falsely of variants of vectors.
  Kind kind_ = Kind::kNull;
  bool flag_ = false;
  long long whole_ = 0;
  double number_ = 0;
  std::string text_;
  ValueList list_;
  Record record_;
};

template <>
inline const bool* Value::as<bool>() const {
  return kind_ == Kind::kFlag ? &flag_ : nullptr;
}
template <>
inline const long long* Value::as<long long>() const {
  return kind_ == Kind::kWhole ? &whole_ : nullptr;
}
template <>
inline const double* Value::as<double>() const {
  return kind_ == Kind::kNumber ? &number_ : nullptr;
}
template <>
inline const std::string* Value::as<std::string>() const {
  return kind_ == Kind::kText ? &text_ : nullptr;
}
template <>
inline const ValueList* Value::as<ValueList>() const {
  return kind_ == Kind::kList ? &list_ : nullptr;
}
template <>
inline const Record* Value::as<Record>() const {
  return kind_ == Kind::kRecord ? &record_ : nullptr;
}

// The value named `name` in a record; null when it has none.
const Value& fieldOf(const Record& r, const std::string& name);

}  // namespace nr
