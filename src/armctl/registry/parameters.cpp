#include "armctl/registry/parameters.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "armctl/error.hpp"
#include "armctl/names.hpp"

namespace armctl::registry {

int KeySpec::entries(int dof, int params) const {
  switch (size) {
    case Size::scalar: return 1;
    case Size::per_joint: return dof;
    case Size::per_parameter: return params;
    case Size::fixed: return fixed;
    case Size::any: return -1;
  }
  return 1;
}

// What a list's length follows, for a length error: a 2-list for a 7-joint arm, or a Gamma of the
// full parameter count for an arm adapting its base parameters, should say which count it missed.
std::string size_meaning(Size size) {
  switch (size) {
    case Size::per_joint: return " (one per joint)";
    case Size::per_parameter:
      return " (one per model parameter theta_i, listed by `armctl model SCENARIO`; for a urdf arm "
             "robot.parameters: base or full sets how many)";
    default: return "";
  }
}

std::string KeySpec::default_text() const {
  if (required) return "required";
  switch (kind) {
    case Kind::choice: return default_choice;
    case Kind::text: return default_choice.empty() ? "none" : default_choice;
    case Kind::flag: return default_flag ? "true" : "false";
    case Kind::box:
    case Kind::rows: return "none";
    case Kind::number: return fmt::format("{:g}", default_value.at(0));
    case Kind::list: {
      if (default_value.empty()) return size == Size::any ? "none" : "zeros";
      std::vector<std::string> v;
      for (double x : default_value) v.push_back(fmt::format("{:.6g}", x));
      return fmt::format("[{}]", join(v));
    }
  }
  return "";
}

KeySpec number(std::string name, Sign sign, std::string unit, std::string meaning) {
  KeySpec k;
  k.name = std::move(name);
  k.kind = Kind::number;
  k.sign = sign;
  k.unit = std::move(unit);
  k.meaning = std::move(meaning);
  return k;
}

KeySpec list(std::string name, Size size, Sign sign, std::string unit, std::string meaning) {
  KeySpec k = number(std::move(name), sign, std::move(unit), std::move(meaning));
  k.kind = Kind::list;
  k.size = size;
  return k;
}

KeySpec rows(std::string name, Size size, int max_rows, Sign sign, std::string unit,
             std::string meaning) {
  KeySpec k = list(std::move(name), size, sign, std::move(unit), std::move(meaning));
  k.kind = Kind::rows;
  k.max_rows = max_rows;
  return k;
}

KeySpec choice(std::string name, std::vector<std::string> choices, std::string meaning) {
  KeySpec k;
  k.name = std::move(name);
  k.kind = Kind::choice;
  k.choices = std::move(choices);
  k.meaning = std::move(meaning);
  return k;
}

KeySpec flag(std::string name, bool fallback, std::string meaning) {
  KeySpec k;
  k.name = std::move(name);
  k.kind = Kind::flag;
  k.required = false;
  k.default_flag = fallback;
  k.meaning = std::move(meaning);
  return k;
}

KeySpec text(std::string name, bool required, std::string fallback, std::string meaning) {
  KeySpec k;
  k.name = std::move(name);
  k.kind = Kind::text;
  k.required = required;
  k.default_choice = std::move(fallback);
  k.meaning = std::move(meaning);
  return k;
}

KeySpec file_name(std::string name, std::string meaning) {
  KeySpec k = text(std::move(name), true, "", std::move(meaning));
  k.file = true;
  return k;
}

KeySpec parameter_box(std::string name, std::string meaning) {
  KeySpec k;
  k.name = std::move(name);
  k.kind = Kind::box;
  k.size = Size::per_parameter;
  k.required = false;
  k.meaning = std::move(meaning);
  return k;
}

KeySpec with_default(KeySpec k, std::vector<double> value) {
  k.required = false;
  k.default_value = std::move(value);
  return k;
}

KeySpec with_default_choice(KeySpec k, std::string value) {
  k.required = false;
  k.default_choice = std::move(value);
  return k;
}

KeySpec fixed_size(KeySpec k, int entries) {
  k.size = Size::fixed;
  k.fixed = entries;
  return k;
}

KeySpec in_degrees_too(KeySpec k) {
  k.degrees = true;
  return k;
}

ParameterSet& ParameterSet::set(const std::string& name, Value v) {
  values_[name] = std::move(v);
  return *this;
}

double ParameterSet::number(const std::string& name) const {
  return std::get<double>(values_.at(name));
}
const Eigen::VectorXd& ParameterSet::list(const std::string& name) const {
  return std::get<Eigen::VectorXd>(values_.at(name));
}
const std::string& ParameterSet::text(const std::string& name) const {
  return std::get<std::string>(values_.at(name));
}
bool ParameterSet::flag(const std::string& name) const { return std::get<bool>(values_.at(name)); }
const Box& ParameterSet::box(const std::string& name) const {
  return std::get<Box>(values_.at(name));
}
const Eigen::MatrixXd& ParameterSet::rows(const std::string& name) const {
  return std::get<Eigen::MatrixXd>(values_.at(name));
}

namespace {

void check_sign(double v, Sign sign, const std::string& where) {
  if (!std::isfinite(v)) throw InputError(where, "expected a finite number");
  if (sign == Sign::positive && !(v > 0))
    throw InputError(where, fmt::format("expected a positive number, got {:g}", v));
  if (sign == Sign::non_negative && v < 0)
    throw InputError(where, fmt::format("expected a non-negative number, got {:g}", v));
}

void check_box(const Box& b, int size, const std::string& at) {
  if (!b.active()) return;
  if (b.lo.size() != size || b.hi.size() != size)
    throw InputError(
        at, fmt::format("expected theta_min and theta_max of {} entries, got {} and {}", size,
                        b.lo.size(), b.hi.size()));
  check_sign(b.layer, Sign::non_negative, at + ".layer");
  for (int j = 0; j < size; ++j) {
    check_sign(b.lo(j), Sign::any, fmt::format("{}.theta_min[{}]", at, j));
    check_sign(b.hi(j), Sign::any, fmt::format("{}.theta_max[{}]", at, j));
    if (!(b.lo(j) < b.hi(j)))
      throw InputError(at + ".theta_max", fmt::format("entry {}: {} is not above theta_min = {}",
                                                      j + 1, b.hi(j), b.lo(j)));
  }
}

ParameterSet::Value default_of(const KeySpec& k, int size) {
  switch (k.kind) {
    case Kind::choice:
    case Kind::text: return k.default_choice;
    case Kind::flag: return k.default_flag;
    case Kind::box: return Box{};
    case Kind::rows: return Eigen::MatrixXd(0, std::max(size, 0));
    case Kind::number: return k.default_value.at(0);
    case Kind::list: break;
  }
  if (k.default_value.empty()) return Eigen::VectorXd(Eigen::VectorXd::Zero(std::max(size, 0)));
  return Eigen::VectorXd(
      Eigen::Map<const Eigen::VectorXd>(k.default_value.data(), k.default_value.size()));
}

void check_value(const KeySpec& k, const ParameterSet::Value& v, int size, const std::string& at) {
  try {
    switch (k.kind) {
      case Kind::number: check_sign(std::get<double>(v), k.sign, at); break;
      case Kind::flag: std::get<bool>(v); break;
      case Kind::text: std::get<std::string>(v); break;
      case Kind::box: check_box(std::get<Box>(v), size, at); break;
      case Kind::choice: {
        const auto& s = std::get<std::string>(v);
        if (std::find(k.choices.begin(), k.choices.end(), s) == k.choices.end())
          throw InputError(at, "unknown value '" + s + "'" + did_you_mean(s, k.choices) +
                                   "; expected one of: " + join(k.choices));
        break;
      }
      case Kind::rows: {
        const auto& x = std::get<Eigen::MatrixXd>(v);
        if (x.rows() < 1 || x.rows() > k.max_rows)
          throw InputError(at, fmt::format("expected 1 to {} lists, got {}", k.max_rows, x.rows()));
        if (size >= 0 && x.cols() != size)
          throw InputError(at + "[0]", fmt::format("expected {} entries, got {}{}", size, x.cols(),
                                                   size_meaning(k.size)));
        for (int r = 0; r < x.rows(); ++r)
          for (int i = 0; i < x.cols(); ++i)
            check_sign(x(r, i), k.sign, fmt::format("{}[{}][{}]", at, r, i));
        break;
      }
      case Kind::list: {
        const auto& x = std::get<Eigen::VectorXd>(v);
        if (size >= 0 && x.size() != size)
          throw InputError(at, fmt::format("expected {} entries, got {}{}", size, x.size(),
                                           size_meaning(k.size)));
        for (int i = 0; i < x.size(); ++i) check_sign(x(i), k.sign, fmt::format("{}[{}]", at, i));
        break;
      }
    }
  } catch (const std::bad_variant_access&) {
    throw InputError(at, "wrong kind of value (expected a " +
                             std::string(k.kind == Kind::list     ? "list of numbers"
                                         : k.kind == Kind::rows   ? "list of lists of numbers"
                                         : k.kind == Kind::number ? "number"
                                         : k.kind == Kind::flag   ? "flag"
                                         : k.kind == Kind::box    ? "box"
                                                                  : "word") +
                             ")");
  }
}

}  // namespace

ParameterSet complete(const ParameterSet& p, const std::vector<KeySpec>& keys, int dof, int params,
                      const std::string& where) {
  ParameterSet out;
  std::vector<std::string> known;
  for (const auto& k : keys) {
    known.push_back(k.name);
    const std::string at = where + "." + k.name;
    const int size = k.entries(dof, params);
    if (!p.has(k.name)) {
      if (k.required) throw InputError(at, "missing");
      out.set(k.name, default_of(k, size));
      continue;
    }
    const auto& v = p.values().at(k.name);
    check_value(k, v, size, at);
    out.set(k.name, v);
  }
  for (const auto& [name, _] : p.values())
    if (std::find(known.begin(), known.end(), name) == known.end())
      throw InputError(where + "." + name,
                       "unknown key" + did_you_mean(name, known) + "; known: " + join(known));
  return out;
}

}  // namespace armctl::registry
