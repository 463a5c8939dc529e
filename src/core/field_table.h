// Owns a result struct's fields, named once: a FieldTable lists each field of a struct with its
// name, how it becomes a Value and how it is read back, and when it is written. One table per
// result struct drives the JSON writers (io writes the records it makes), the Python dicts (the
// same records, every field) and the printed tables (fields looked up by name), so that adding
// a field to a result is one line.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <initializer_list>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "core/record.h"

namespace nr {

// How the value types of result structs become Values and are read back.
inline Value toValue(bool x) { return x; }
inline Value toValue(int x) { return x; }
inline Value toValue(long x) { return x; }
inline Value toValue(unsigned x) { return x; }
inline Value toValue(double x) { return x; }
inline Value toValue(const std::string& x) { return x; }
inline Value toValue(const std::optional<double>& x) { return x ? Value(*x) : Value(); }
inline Value toValue(const Eigen::Vector3d& x) { return ValueList{x.x(), x.y(), x.z()}; }
template <size_t N>
Value toValue(const double (&xs)[N]) {
  ValueList out;
  for (double x : xs) out.push_back(x);
  return out;
}
template <class T>
Value toValue(const std::vector<T>& xs) {
  ValueList out;
  for (const T& x : xs) out.push_back(toValue(x));
  return out;
}

inline void fromValue(const Value& v, bool& x) { x = v.flag(); }
inline void fromValue(const Value& v, int& x) { x = static_cast<int>(v.whole()); }
inline void fromValue(const Value& v, long& x) { x = static_cast<long>(v.whole()); }
inline void fromValue(const Value& v, unsigned& x) { x = static_cast<unsigned>(v.whole()); }
inline void fromValue(const Value& v, double& x) { x = v.number(); }
inline void fromValue(const Value& v, std::string& x) { x = v.text(); }
inline void fromValue(const Value& v, std::optional<double>& x) {
  x = v.isNull() ? std::nullopt : std::optional<double>(v.number());
}
inline void fromValue(const Value& v, Eigen::Vector3d& x) {
  const ValueList& l = v.list();
  for (int i = 0; i < 3; ++i) x[i] = i < static_cast<int>(l.size()) ? l[size_t(i)].number() : 0;
}
template <size_t N>
void fromValue(const Value& v, double (&xs)[N]) {
  const ValueList& l = v.list();
  for (size_t i = 0; i < N; ++i) xs[i] = i < l.size() ? l[i].number() : 0;
}
template <class T>
void fromValue(const Value& v, std::vector<T>& xs) {
  xs.clear();
  for (const Value& e : v.list()) {
    xs.emplace_back();
    fromValue(e, xs.back());
  }
}

template <class R>
class FieldTable {
 public:
  // `every`: every field (a Python dict, which must read back whole), not only those written.
  using Getter = std::function<Value(const R&, bool every)>;
  using Setter = std::function<void(R&, const Value&)>;
  using Test = std::function<bool(const R&)>;
  struct Field {
    std::string name;
    Getter get;
    Setter set;    // empty for a computed field: written, never read back
    Test written;  // empty: always written
  };

  // A named member of a value type above (of R or of a base of R), for the lists below.
  struct Member {
    template <class T, class B, class = std::enable_if_t<std::is_base_of_v<B, R>>>
    Member(const char* name, T B::*member)
        : field{name,
                [member](const R& r, bool) { return toValue(r.*member); },
                [member](R& r, const Value& v) { fromValue(v, r.*member); },
                {}} {}
    Field field;
  };
  // Members, always written.
  FieldTable& add(std::initializer_list<Member> members) {
    for (const Member& m : members) fields_.push_back(m.field);
    return *this;
  }
  // Members written only when `test` holds (a dict has them always).
  FieldTable& when(const Test& test, std::initializer_list<Member> members) {
    for (const Member& m : members) {
      fields_.push_back(m.field);
      fields_.back().written = test;
    }
    return *this;
  }
  // A member of a value type above (of R or of a base of R).
  template <class T, class B, class = std::enable_if_t<std::is_base_of_v<B, R>>>
  FieldTable& add(std::string name, T B::*member) {
    fields_.push_back(Field{std::move(name),
                            [member](const R& r, bool) { return toValue(r.*member); },
                            [member](R& r, const Value& v) { fromValue(v, r.*member); },
                            {}});
    return *this;
  }
  // A member struct with a table of its own, as a record.
  template <class S>
  FieldTable& add(std::string name, S R::*member, FieldTable<S> sub) {
    fields_.push_back(
        Field{std::move(name),
              [member, sub](const R& r, bool every) { return Value(sub.make(r.*member, every)); },
              [member, sub](R& r, const Value& v) { r.*member = sub.read(v.record()); },
              {}});
    return *this;
  }
  // A list of structs with a table of their own, as a list of records.
  template <class S>
  FieldTable& add(std::string name, std::vector<S> R::*member, FieldTable<S> sub) {
    fields_.push_back(Field{std::move(name),
                            [member, sub](const R& r, bool every) {
                              ValueList out;
                              for (const S& s : r.*member) out.push_back(sub.make(s, every));
                              return Value(std::move(out));
                            },
                            [member, sub](R& r, const Value& v) {
                              (r.*member).clear();
                              for (const Value& e : v.list())
                                (r.*member).push_back(sub.read(e.record()));
                            },
                            {}});
    return *this;
  }
  // A value computed from the struct: written, never read back.
  FieldTable& computed(std::string name, std::function<Value(const R&)> get) {
    fields_.push_back(Field{std::move(name), [get](const R& r, bool) { return get(r); }, {}, {}});
    return *this;
  }
  // The field added last is written only when `test` holds (a dict has it always).
  FieldTable& when(Test test) {
    fields_.back().written = std::move(test);
    return *this;
  }

  // The fields written, in order (a file's).
  Record write(const R& r) const { return make(r, false); }
  // Every field (a Python dict's, which reads back whole).
  Record every(const R& r) const { return make(r, true); }
  Record make(const R& r, bool every) const {
    Record out;
    for (const Field& f : fields_)
      if (every || !f.written || f.written(r)) out.emplace_back(f.name, f.get(r, every));
    return out;
  }
  // The struct back from a record: every field it has; the others keep their defaults.
  R read(const Record& rec) const {
    R r{};
    for (const Field& f : fields_) {
      if (!f.set) continue;
      for (const auto& [key, value] : rec)
        if (key == f.name) {
          f.set(r, value);
          break;
        }
    }
    return r;
  }
  // One field's value, by name (null when there is no such field).
  Value get(const R& r, const std::string& name) const {
    for (const Field& f : fields_)
      if (f.name == name) return f.get(r, true);
    return {};
  }
  const std::vector<Field>& fields() const { return fields_; }

 private:
  std::vector<Field> fields_;
};

}  // namespace nr
