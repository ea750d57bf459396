#include "armctl/tuning/journal.hpp"

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include <fmt/format.h>
#include <unistd.h>

#include "armctl/error.hpp"
#include "armctl/io/limits.hpp"
#include "armctl/io/xxh64.hpp"
#include "armctl/version.hpp"

namespace armctl::tuning {

namespace {

// One line of JSON text; bytes that are not UTF-8 (a string from an input) become U+FFFD rather
// than an exception.
std::string line_text(const io::Json& j) {
  return j.dump(-1, ' ', false, io::Json::error_handler_t::replace);
}

}  // namespace

io::Json journal_key(const io::Scenario& sc, const TuningSpec& spec) {
  io::Json tuning = spec.resolved;
  if (tuning.contains("optimizer") && tuning["optimizer"].is_object()) {
    tuning["optimizer"].erase("evals");
    tuning["optimizer"].erase("budget_s");
  }
  io::Json arm = io::Json::object();
  for (const auto& p : sc.robot->physical_parameters()) arm[p.name] = p.value;
  const io::Json key = {{"scenario", sc.resolved}, {"tuning", tuning}, {"arm", arm}};
  return io::Json::parse(line_text(key));  // integers and doubles typed as they read back
}

std::string journal_hash(const io::Json& key) {
  const std::string text = line_text(key);
  return fmt::format("{:016x}", io::xxh64(text.data(), text.size()));
}

io::Json journal_header(const io::Scenario& sc, const TuningSpec& spec, const io::Json& key) {
  io::Json names = io::Json::array();
  for (const auto& p : spec.free) names.push_back(p.name);
  return {{"armctl_tune_journal", kJournalFormat},
          {"version", kVersion},
          {"git_revision", kGitRevision},
          {"scenario_file", sc.file},
          {"dim", spec.dim},
          {"free", names},
          {"hash", journal_hash(key)},
          {"key", key}};
}

namespace {

// "/tuning/envelope/points/0/1" -> "tuning.envelope.points[0][1]"; "/scenario/controller/Kp" ->
// "controller.Kp"; "/arm/m1" -> "the arm's physical parameter m1".
std::string key_name(const std::string& pointer) {
  std::vector<std::string> parts;
  for (std::size_t i = 1; i <= pointer.size();) {
    const std::size_t j = std::min(pointer.find('/', i), pointer.size());
    std::string p = pointer.substr(i, j - i);
    for (std::size_t k; (k = p.find("~1")) != std::string::npos;) p.replace(k, 2, 1, '/');
    for (std::size_t k; (k = p.find("~0")) != std::string::npos;) p.replace(k, 2, 1, '~');
    parts.push_back(p);
    i = j + 1;
  }
  if (parts.empty()) return "the journal's key";
  std::string name = parts[0] == "arm"      ? "the arm's physical parameter "
                     : parts[0] == "tuning" ? "tuning"
                                            : "";
  for (std::size_t k = 1; k < parts.size(); ++k) {
    const bool index =
        !parts[k].empty() && std::all_of(parts[k].begin(), parts[k].end(), ::isdigit);
    if (index)
      name += "[" + parts[k] + "]";
    else if (parts[k] == "-")
      name += "[end]";
    else
      name += (name.empty() || name.back() == ' ' ? "" : ".") + parts[k];
  }
  return name;
}

std::string short_text(const io::Json& v) {
  std::string s = line_text(v);
  return s.size() > 80 ? s.substr(0, 77) + "..." : s;
}

}  // namespace

std::string key_difference(const io::Json& recorded, const io::Json& now) {
  if (recorded == now) return "";
  const io::Json patch = io::Json::diff(recorded, now);
  if (patch.empty()) return "";
  const io::Json& op = patch[0];
  const std::string path = op["path"].get<std::string>();
  const std::string name = key_name(path);
  if (op["op"] == "add")
    return fmt::format("{} is {} now, absent in the journal", name, short_text(op["value"]));
  const std::string was = short_text(recorded.at(io::Json::json_pointer(path)));
  if (op["op"] == "remove") return fmt::format("{} is {} in the journal, absent now", name, was);
  return fmt::format("{} is {} in the journal, {} now", name, was, short_text(op["value"]));
}

io::Json journal_line(const Trial& t, const io::Json& params, const TrialResult& r, double t_s) {
  io::Json j = {{"id", t.id}, {"stage", t.stage}, {"round", t.round}};
  if (t.start >= 0) j["start"] = t.start;
  j["u"] = t.u;
  j["params"] = params;
  j["f"] = t.f;
  j["violation"] = r.worst.violation;
  j["feasible"] = r.worst.feasible;
  j["status"] = r.worst.status;
  j["worst_plant"] = r.worst_plant;
  j["f_per_plant"] = r.f_per_plant;
  j["metrics"] = score_json(r.worst);
  j["wall_s"] = r.wall_s;
  j["t_s"] = t_s;
  return j;
}

namespace {

long integer_at(const io::Json& j, const char* key, long lo, long hi) {
  if (!j.contains(key) || !j[key].is_number_integer())
    throw std::invalid_argument(fmt::format("key '{}': expected an integer", key));
  const long v =
      j[key].is_number_unsigned() && j[key].get<std::uint64_t>() > static_cast<std::uint64_t>(hi)
          ? hi + 1
          : j[key].get<long>();
  if (v < lo || v > hi)
    throw std::invalid_argument(fmt::format("key '{}': expected {} to {}", key, lo, hi));
  return v;
}

std::vector<double> numbers_at(const io::Json& j, const char* key) {
  if (!j.contains(key) || !j[key].is_array())
    throw std::invalid_argument(fmt::format("key '{}': expected a list of numbers", key));
  std::vector<double> v;
  for (const auto& x : j[key]) {
    if (!x.is_number())
      throw std::invalid_argument(fmt::format("key '{}': expected a list of numbers", key));
    v.push_back(x.get<double>());
  }
  return v;
}

// A trial line; std::invalid_argument naming the key at fault.
JournalTrial parse_trial(const io::Json& j, int dim) {
  JournalTrial e;
  Trial& t = e.trial;
  t.id = integer_at(j, "id", 0, LONG_MAX / 4);
  if (!j.contains("stage") || !j["stage"].is_string() ||
      (j["stage"] != "baseline" && j["stage"] != "global" && j["stage"] != "local"))
    throw std::invalid_argument("key 'stage': expected baseline, global or local");
  t.stage = j["stage"].get<std::string>();
  t.round = static_cast<int>(integer_at(j, "round", 0, INT_MAX));
  if (j.contains("start")) t.start = static_cast<int>(integer_at(j, "start", 0, INT_MAX));
  t.u = numbers_at(j, "u");
  if (static_cast<int>(t.u.size()) != dim ||
      std::any_of(t.u.begin(), t.u.end(), [](double x) { return !(x >= 0 && x <= 1); }))
    throw std::invalid_argument(
        fmt::format("key 'u': expected {} numbers in [0, 1] (the header's dim)", dim));
  t.f = json_number(j, "f");
  if (!std::isfinite(t.f)) throw std::invalid_argument("key 'f': expected a finite number");
  if (!j.contains("metrics")) throw std::invalid_argument("key 'metrics': missing");
  try {
    e.result.worst = score_from_json(j["metrics"]);
  } catch (const std::invalid_argument& err) {
    throw std::invalid_argument(std::string("metrics: ") + err.what());
  }
  if (e.result.worst.f != t.f) throw std::invalid_argument("key 'f': differs from metrics.f");
  e.result.f_per_plant = numbers_at(j, "f_per_plant");
  e.result.worst_plant = static_cast<int>(integer_at(
      j, "worst_plant", 0, std::max<long>(0, static_cast<long>(e.result.f_per_plant.size()) - 1)));
  e.result.wall_s = json_number(j, "wall_s");
  e.t_s = json_number(j, "t_s");
  if (!(e.t_s >= 0)) throw std::invalid_argument("key 't_s': expected a number >= 0");
  return e;
}

void check_header(const io::Json& h) {
  if (!h.is_object() || !h.contains("armctl_tune_journal"))
    throw std::invalid_argument("not the header of an armctl tune journal");
  if (h["armctl_tune_journal"] != kJournalFormat)
    throw std::invalid_argument(fmt::format("journal format {} (this armctl reads format {})",
                                            h["armctl_tune_journal"].dump(), kJournalFormat));
  integer_at(h, "dim", 1, INT_MAX);
  if (!h.contains("key") || !h["key"].is_object())
    throw std::invalid_argument("key 'key': expected an object");
}

struct Fd {
  int fd;
  ~Fd() { ::close(fd); }
};

// The reading state: lines seen, the segment's last t_s.
class Reader {
 public:
  explicit Reader(const std::string& path) : path_(path) {}

  void line(const std::string& text) {
    ++line_no_;
    try {
      const io::Json j = io::Json::parse(text);
      if (line_no_ == 1) {
        check_header(j);
        c_.header = j;
      } else if (j.is_object() && j.contains("resume")) {
        end_segment();
        ++c_.segments;
      } else {
        if (!j.is_object()) throw std::invalid_argument("expected a JSON object");
        c_.trials.push_back(parse_trial(j, c_.header["dim"].get<int>()));
        io::enforce_limit(io::kMaxTuneSamples, static_cast<double>(c_.trials.size()), path_);
        segment_s_ = std::max(segment_s_, c_.trials.back().t_s);
      }
    } catch (const io::Json::exception& e) {
      throw InputError(where(), std::string("not valid JSON: ") + e.what());
    } catch (const std::invalid_argument& e) {
      throw InputError(where(), e.what());
    }
  }

  JournalContents finish(const std::string& rest, std::uint64_t valid_bytes) {
    if (!rest.empty()) {
      if (line_no_ == 0) throw InputError(path_, "the header line is incomplete (no line break)");
      c_.dropped = fmt::format(
          "{}: ignored line {}, cut short (no line break): the search was killed "
          "while writing it; that trial runs again",
          path_, line_no_ + 1);
    }
    if (line_no_ == 0) throw InputError(path_, "empty: no header line");
    end_segment();
    c_.valid_bytes = valid_bytes;
    return std::move(c_);
  }

 private:
  std::string where() const { return fmt::format("{}: line {}", path_, line_no_); }
  void end_segment() {
    c_.spent_s += segment_s_;
    segment_s_ = 0;
  }
  const std::string& path_;
  JournalContents c_;
  long line_no_ = 0;
  double segment_s_ = 0;
};

}  // namespace

JournalContents read_journal(const std::string& path) {
  const Fd fd{io::open_regular_for_reading(path)};
  const auto max_line = static_cast<std::size_t>(io::limit_value(io::kMaxInputBytes));
  Reader reader(path);
  std::string pending;
  std::uint64_t valid = 0;
  char buf[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd.fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw InputError(path, std::string("read failed: ") + std::strerror(errno));
    if (n == 0) break;
    pending.append(buf, static_cast<std::size_t>(n));
    std::size_t begin = 0;
    for (std::size_t nl; (nl = pending.find('\n', begin)) != std::string::npos; begin = nl + 1) {
      reader.line(pending.substr(begin, nl - begin));
      valid += nl + 1 - begin;
    }
    pending.erase(0, begin);
    if (pending.size() > max_line)
      throw InputError(path,
                       io::limit_message(io::kMaxInputBytes, static_cast<double>(pending.size())) +
                           " (one line of the journal)");
  }
  return reader.finish(pending, valid);
}

JournalWriter::JournalWriter(const std::string& path, const io::Json& header) : path_(path) {
  io::write_file_atomically(path, [&](std::ostream& o) { o << line_text(header) << '\n'; });
  file_ = io::AppendFile(path, std::nullopt);
}

JournalWriter::JournalWriter(const std::string& path, std::uint64_t valid_bytes,
                             const io::Json& resume_line)
    : path_(path), file_(path, valid_bytes) {
  append(resume_line);
  if (!error_.empty()) throw InputError(path, error_);
}

void JournalWriter::append(const io::Json& line) noexcept {
  if (!error_.empty()) return;  // one gap, not a journal with holes in the middle
  try {
    const int err = file_.append(line_text(line) + '\n');
    if (err) error_ = std::string("write failed: ") + std::strerror(err);
  } catch (const std::exception& e) {
    error_ = e.what();
  }
}

}  // namespace armctl::tuning
