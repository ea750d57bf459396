#include "armctl/analysis/compare.hpp"

#include <fmt/format.h>

namespace armctl::analysis {
namespace {

std::string short_dump(const Json& j) {
  std::string s = j.dump();
  return s.size() > 80 ? s.substr(0, 77) + "..." : s;
}

// First path at which two JSON trees differ, or none.
std::optional<std::string> first_difference(const Json& a, const Json& b, const std::string& path) {
  if (a.is_object() && b.is_object()) {
    for (auto it = a.begin(); it != a.end(); ++it) {
      const std::string p = path + "." + it.key();
      if (!b.contains(it.key()))
        return fmt::format("{}: {} vs (absent)", p, short_dump(it.value()));
      if (auto d = first_difference(it.value(), b.at(it.key()), p)) return d;
    }
    for (auto it = b.begin(); it != b.end(); ++it)
      if (!a.contains(it.key()))
        return fmt::format("{}.{}: (absent) vs {}", path, it.key(), short_dump(it.value()));
    return std::nullopt;
  }
  if (a.is_number() && b.is_number()) {
    if (a.get<double>() == b.get<double>()) return std::nullopt;
    return fmt::format("{}: {} vs {}", path, short_dump(a), short_dump(b));
  }
  if (a.is_array() && b.is_array() && a.size() == b.size()) {
    for (std::size_t i = 0; i < a.size(); ++i)
      if (first_difference(a[i], b[i], path))
        return fmt::format("{}: {} vs {}", path, short_dump(a), short_dump(b));
    return std::nullopt;
  }
  if (a == b) return std::nullopt;
  return fmt::format("{}: {} vs {}", path, short_dump(a), short_dump(b));
}

std::string fmt_opt(const std::optional<double>& v, const char* spec, const char* none) {
  return v ? fmt::format(fmt::runtime(spec), *v) : none;
}

}  // namespace

Json comparable_part(const Json& r) {
  Json out = Json::object();
  for (const char* s : {"robot", "trajectory", "limits", "initial"})
    out[s] = r.contains(s) ? r.at(s) : Json(nullptr);
  Json sim = Json::object();
  for (const char* k : {"duration", "settle_after", "settle_band"})
    if (r.contains("simulation") && r.at("simulation").contains(k))
      sim[k] = r.at("simulation").at(k);
  out["simulation"] = sim;
  return out;
}

std::optional<Mismatch> find_mismatch(const Json& ra, const Json& rb) {
  const Json a = comparable_part(ra), b = comparable_part(rb);
  for (auto it = a.begin(); it != a.end(); ++it)
    if (auto d = first_difference(it.value(), b.at(it.key()), it.key()))
      return Mismatch{it.key(), *d};
  return std::nullopt;
}

std::string gains_inline(const Json& c) {
  std::string out;
  for (auto it = c.begin(); it != c.end(); ++it) {
    if (it.key() == "type") continue;
    std::string v;
    if (it.value().is_array()) {
      for (const auto& x : it.value())
        v += (v.empty() ? "" : ", ") +
             (x.is_number() ? fmt::format("{:.4g}", x.get<double>()) : x.dump());
      v = "[" + v + "]";
    } else if (it.value().is_number()) {
      v = fmt::format("{:.4g}", it.value().get<double>());
    } else {
      v = it.value().is_string() ? it.value().get<std::string>() : it.value().dump();
    }
    out += (out.empty() ? "" : " ") + it.key() + "=" + v;
  }
  return out;
}

Json compare_json(const std::vector<CompareEntry>& entries, const CompareSettings& s) {
  Json runs = Json::array();
  for (const auto& e : entries) {
    Json j = {{"name", e.name},     {"file", e.file},     {"controller", e.controller},
              {"status", e.status}, {"wall_s", e.wall_s}, {"gains", e.gains}};
    if (!e.message.empty()) j["message"] = e.message;
    if (e.metrics) {
      const Metrics& m = *e.metrics;
      Json joints = Json::array();
      for (const auto& jm : m.joints) joints.push_back(to_json(jm));
      j["joints"] = joints;
      j["settling_time"] = finite_or_null(slowest_settling(m.joints));
      j["within_band_after"] = m.within_band_after;
      j["param_error"] = finite_or_null(m.param_error);
      j["t_end"] = m.t_end;
    }
    runs.push_back(j);
  }
  return {{"settle_after", s.settle_after},
          {"settle_band", s.settle_band},
          {"allow_different", s.allow_different},
          {"runs", runs}};
}

std::string compare_markdown(const std::vector<CompareEntry>& entries, const CompareSettings& s) {
  std::string out = fmt::format(
      "# armctl compare\n\nBand {:g} rad; \"after\" means t >= {:g} s. Settling time: first t "
      "after "
      "which |e_i| stays inside the band (\"never\" if it leaves it at the end). Saturated: "
      "fraction "
      "of time with |tau_cmd_i| > tau_max_i (measured in the loop). Parameter error: ||theta - "
      "theta_hat(T)||.{}\n\n",
      s.settle_band, s.settle_after,
      s.allow_different ? " **--allow-different: the scenarios differ in robot, trajectory, "
                          "limits, initial state or settling window.**"
                        : "");
  out +=
      "| run | controller | status | joint | max abs e after (rad) | settling time (s) | RMS e "
      "after "
      "(rad) | peak tau (N m) | saturated | param error | wall (s) |\n";
  out += "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& e : entries) {
    if (!e.metrics) {
      out += fmt::format("| {} | {} | {} | - | - | - | - | - | - | - | {:.3g} |\n", e.name,
                         e.controller, e.status, e.wall_s);
      continue;
    }
    const Metrics& m = *e.metrics;
    for (std::size_t i = 0; i < m.joints.size(); ++i) {
      const auto& j = m.joints[i];
      const bool first = i == 0;
      out += fmt::format(
          "| {} | {} | {} | {} | {:.3e} | {} | {:.3e} | {:.1f} | {:.3f} | {} | {} |\n",
          first ? e.name : "", first ? e.controller : "", first ? e.status : "", i + 1,
          j.max_abs_e_after, fmt_opt(j.settling_time, "{:.3f}", "never"), j.rms_e_after, j.peak_tau,
          j.saturated_fraction, first ? fmt_opt(m.param_error, "{:.4g}", "-") : "",
          first ? fmt::format("{:.3g}", e.wall_s) : "");
    }
  }
  out += "\n## Gains\n\n| run | file | gains |\n|---|---|---|\n";
  for (const auto& e : entries)
    out += fmt::format("| {} | {} | `{}` |\n", e.name, e.file, gains_inline(e.gains));
  bool any_message = false;
  for (const auto& e : entries)
    if (!e.message.empty()) {
      if (!any_message) out += "\n## Messages\n\n";
      any_message = true;
      out += fmt::format("- {}: {}\n", e.name, e.message);
    }
  return out;
}

}  // namespace armctl::analysis
