#pragma once
/// @file
/// The typed parameter set a registered type is built from (name -> number, list, word or flag),
/// and the description of each key: kind, size, sign, unit, default, meaning. YAML is read into a
/// ParameterSet at the edge (io/builders.cpp); C++ code fills one directly.
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include <Eigen/Core>

namespace armctl::registry {

/// text: any word, e.g. a file name; rows: a list of lists of `size` entries each (e.g. waypoints,
/// one entry per joint each), at most `max_rows` of them.
enum class Kind { number, list, choice, flag, box, text, rows };
/// Entries of a list; `any`: a list of any length (empty by default) that its builder checks, e.g.
/// a robot key per joint when the joint count comes from the robot's own file.
enum class Size { scalar, per_joint, per_parameter, fixed, any };
/// The sign a number (or every entry of a list) must have.
enum class Sign {
  any,          ///< any finite value
  positive,     ///< > 0
  non_negative  ///< >= 0
};

/// One key of a type: what it holds, its default and what it means (armctl describe).
struct KeySpec {
  std::string name;                   ///< the key, e.g. "Kp"
  Kind kind = Kind::number;           ///< number, list, choice, ...
  Size size = Size::scalar;           ///< list: how many entries
  int fixed = 0;                      ///< entries when size == fixed
  int max_rows = 0;                   ///< kind == rows: the most lists accepted
  Sign sign = Sign::any;              ///< required sign of the numbers
  bool degrees = false;               ///< `name_deg` (degrees) may stand for `name` (rad)
  bool required = true;               ///< else the default below is used
  std::vector<double> default_value;  ///< number: one entry; list: every entry, or empty = zeros
  std::vector<std::string> choices;   ///< kind == choice
  std::string default_choice;         ///< kind == choice or text, and !required
  bool file = false;                  ///< kind == text: a file name, relative to the scenario file
  bool default_flag = false;          ///< kind == flag
  std::string unit;                   ///< SI unit, e.g. "N m/rad"; empty: none
  std::string meaning;                ///< one line
  /// Entries of a list key for an arm with `dof` joints and `params` parameters; -1 for Size::any.
  int entries(int dof, int params) const;
  std::string default_text() const;  ///< "required", "0", "[10, 5]", "zeros", ...
};

/// What a list of this size follows, for length errors: " (one per joint)", "" for scalars.
std::string size_meaning(Size size);

/// Key spec builders, for compact entries.
KeySpec number(std::string name, Sign sign, std::string unit, std::string meaning);
/// A list key (`size` entries; required).
KeySpec list(std::string name, Size size, Sign sign, std::string unit, std::string meaning);
/// A required list of 1 to max_rows lists, each of `size` entries.
KeySpec rows(std::string name, Size size, int max_rows, Sign sign, std::string unit,
             std::string meaning);
/// One of `choices` (required).
KeySpec choice(std::string name, std::vector<std::string> choices, std::string meaning);
/// true or false, `fallback` when not given.
KeySpec flag(std::string name, bool fallback, std::string meaning);
/// A free word; `fallback` empty and `required` false: the empty word stands for "not given".
KeySpec text(std::string name, bool required, std::string fallback, std::string meaning);
/// A required file name; read from a scenario, relative to the scenario file's directory.
KeySpec file_name(std::string name, std::string meaning);
/// `none` (default) or {theta_min: [...], theta_max: [...], layer: 0.01}, one entry per parameter.
KeySpec parameter_box(std::string name, std::string meaning);
KeySpec with_default(KeySpec k, std::vector<double> value);  ///< value empty: zeros
KeySpec with_default_choice(KeySpec k, std::string value);   ///< `k`, optional, default `value`
KeySpec fixed_size(KeySpec k, int entries);                  ///< `k` with exactly `entries` entries
KeySpec in_degrees_too(KeySpec k);  ///< `k`, also accepted as `name_deg` (degrees)

/// A per-parameter box lo <= x <= hi (kind box), e.g. an adaptive law's projection; no entries:
/// none. `layer` is a fraction of the box width (the smooth projection's boundary layer).
struct Box {
  Eigen::VectorXd lo;                            ///< lower bound per parameter
  Eigen::VectorXd hi;                            ///< upper bound per parameter
  double layer = 0.01;                           ///< boundary layer, fraction of hi - lo
  bool active() const { return lo.size() > 0; }  ///< There is a box.
};

/// The typed values of a type's keys, by name (what a factory reads).
/// Thread safety: const reads from any number of threads.
class ParameterSet {
 public:
  /// A number, a list, a word, a flag, a box or rows.
  using Value = std::variant<double, Eigen::VectorXd, std::string, bool, Box, Eigen::MatrixXd>;
  ParameterSet& set(const std::string& name, Value v);  ///< Sets (or replaces) `name`.
  bool has(const std::string& name) const { return values_.count(name) > 0; }  ///< Given?
  /// Throw std::out_of_range (absent) or std::bad_variant_access (another kind).
  double number(const std::string& name) const;
  const Eigen::VectorXd& list(const std::string& name) const;  ///< As number(), a list
  const Eigen::MatrixXd& rows(const std::string& name) const;  ///< one row per inner list
  const std::string& text(const std::string& name) const;      ///< As number(), a word
  bool flag(const std::string& name) const;                    ///< As number(), a flag
  const Box& box(const std::string& name) const;               ///< As number(), a box
  const std::map<std::string, Value>& values() const { return values_; }  ///< All, by name

 private:
  std::map<std::string, Value> values_;
};

/// Fills defaults and checks presence, sizes, signs and choices of `p` against `keys`, for a set
/// made in C++ (the YAML reader checks as it reads). InputError naming `where` and the key; keys
/// not in `keys` are errors too.
ParameterSet complete(const ParameterSet& p, const std::vector<KeySpec>& keys, int dof, int params,
                      const std::string& where);

}  // namespace armctl::registry
