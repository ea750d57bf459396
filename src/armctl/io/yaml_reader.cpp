#include "armctl/io/yaml_reader.hpp"

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>
#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fmt/format.h>

#include "armctl/error.hpp"
#include "armctl/io/limits.hpp"
#include "armctl/names.hpp"

namespace armctl::io {

YamlReader::YamlReader(YAML::Node node, std::string file, std::string path,
                       nlohmann::ordered_json& resolved)
    : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)), resolved_(resolved) {
  if (!resolved_.is_object()) resolved_ = nlohmann::ordered_json::object();
  if (node_ && !node_.IsNull() && !node_.IsMap())
    throw InputError(where(), "expected a mapping of keys to values");
}

std::string YamlReader::where(const std::string& key) const {
  std::string p = path_;
  if (!key.empty()) p = p.empty() ? key : p + "." + key;
  return p.empty() ? file_ : file_ + ": " + p;
}

void YamlReader::fail(const std::string& key, const std::string& what) const {
  throw InputError(where(key), what);
}

bool YamlReader::has(const std::string& key) const {
  if (!node_ || !node_.IsMap() || !node_[key]) return false;
  // `key: ~` or `key:` with nothing: refused rather than read as absent (the default).
  if (node_[key].IsNull()) fail(key, "has no value; give one, or remove the key for the default");
  return true;
}

bool YamlReader::has_angle(const std::string& key) const { return has(key) || has(key + "_deg"); }

YamlReader YamlReader::child(const std::string& key) {
  if (!has(key)) fail(key, "missing required section");
  auto r = optional_child(key);
  return std::move(*r);
}

std::optional<YamlReader> YamlReader::optional_child(const std::string& key) {
  mark(key);
  if (!has(key)) return std::nullopt;
  const YAML::Node n = node_[key];
  if (!n.IsMap()) fail(key, "expected a mapping (a section of key: value lines)");
  return YamlReader(n, file_, path_.empty() ? key : path_ + "." + key, resolved_[key]);
}

YamlReader YamlReader::section(const std::string& key) {
  if (auto r = optional_child(key)) return std::move(*r);
  return YamlReader(YAML::Node(YAML::NodeType::Map), file_, path_.empty() ? key : path_ + "." + key,
                    resolved_[key]);
}

double YamlReader::scalar(const YAML::Node& n, const std::string& key, Sign sign) const {
  if (!n.IsScalar()) fail(key, "expected a number");
  double v = 0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    fail(key, "expected a number, got '" + n.Scalar() + "'");
  }
  if (!std::isfinite(v)) fail(key, "expected a finite number, got '" + n.Scalar() + "'");
  if (sign == Sign::positive && !(v > 0))
    fail(key, "expected a positive number, got " + n.Scalar());
  if (sign == Sign::non_negative && v < 0)
    fail(key, "expected a non-negative number, got " + n.Scalar());
  return v;
}

double YamlReader::number(const std::string& key, Sign sign) {
  mark(key);
  if (!has(key)) fail(key, "missing required number");
  const double v = scalar(node_[key], key, sign);
  resolved_[key] = v;
  return v;
}

double YamlReader::number(const std::string& key, double fallback, Sign sign) {
  if (has(key)) return number(key, sign);
  mark(key);
  resolved_[key] = fallback;
  return fallback;
}

long YamlReader::integer(const std::string& key, long fallback, long min_value, long max_value) {
  mark(key);
  long v = fallback;
  if (has(key)) {
    const YAML::Node n = node_[key];
    const std::string range = fmt::format("an integer in [{}, {}]", min_value, max_value);
    try {
      if (!n.IsScalar()) throw YAML::Exception(YAML::Mark(), "");
      v = n.as<long>();  // yaml-cpp refuses what does not fit a long
    } catch (const YAML::Exception&) {
      fail(key, "expected " + range + (n.IsScalar() ? ", got '" + n.Scalar() + "'" : ""));
    }
    if (v < min_value)
      fail(key, fmt::format("expected an integer >= {}, got {}", min_value, n.Scalar()));
    if (v > max_value)
      fail(key, fmt::format("expected an integer <= {}, got {}", max_value, n.Scalar()));
  }
  resolved_[key] = v;
  return v;
}

namespace {

struct TreeCheck {
  std::string label;
  double max_nodes, max_depth, max_list;
  long nodes = 0;

  void visit(const YAML::Node& n, int depth, const std::string& at) {
    if (++nodes > max_nodes)
      throw InputError(label, limit_message(kMaxYamlNodes, static_cast<double>(nodes)));
    if (depth > max_depth) throw InputError(label + at, limit_message(kMaxYamlDepth, depth));
    if (n.IsSequence()) {
      if (n.size() > max_list)
        throw InputError(label + at, limit_message(kMaxListLength, static_cast<double>(n.size())));
      std::size_t i = 0;
      for (const auto& x : n)
        visit(x, depth + 1, fmt::format("{}[{}]", at.empty() ? ": " : at, i++));
    } else if (n.IsMap()) {
      if (n.size() > max_list)
        throw InputError(label + at, limit_message(kMaxListLength, static_cast<double>(n.size())));
      std::set<std::string> seen;
      for (const auto& kv : n) {
        if (!kv.first.IsScalar())
          throw InputError(label + at, "a key must be a plain name, not a list or a mapping");
        const std::string k = kv.first.Scalar();
        const std::string sub = at.empty() ? ": " + k : at + "." + k;
        if (!seen.insert(k).second)
          throw InputError(label + sub, "duplicate key: given twice in the same section; keep one");
        ++nodes;
        visit(kv.second, depth + 1, sub);
      }
    }
  }
};

}  // namespace

void check_yaml_tree(const YAML::Node& root, const std::string& label) {
  TreeCheck c{label, limit_value(kMaxYamlNodes), limit_value(kMaxYamlDepth),
              limit_value(kMaxListLength)};
  c.visit(root, 0, "");
}

YAML::Node load_yaml_file(const std::string& path) {
  // Opened once, without blocking on a FIFO; checked to be a regular file within the size limit
  // before a byte is parsed.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) throw InputError(path, std::string("cannot open: ") + std::strerror(errno));
  struct stat st {};
  const bool ok = ::fstat(fd, &st) == 0;
  if (!ok || !S_ISREG(st.st_mode)) {
    ::close(fd);
    throw InputError(
        path, S_ISDIR(st.st_mode) ? "is a directory, not a YAML file" : "not a regular file");
  }
  try {
    enforce_limit(kMaxInputBytes, static_cast<double>(st.st_size), path);
  } catch (...) {
    ::close(fd);
    throw;
  }
  std::string text(static_cast<std::size_t>(st.st_size), '\0');
  std::size_t got = 0;
  while (got < text.size()) {
    const ssize_t r = ::read(fd, text.data() + got, text.size() - got);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) break;
    got += static_cast<std::size_t>(r);
  }
  ::close(fd);
  text.resize(got);
  return parse_yaml_text(text, path);
}

namespace {

// The first content of a document after its anchors and tags ("&a !t value"), or "" if the
// line holds none of it.
std::string after_properties(std::string rest) {
  const auto strip = [](std::string& x) {
    const auto b = x.find_first_not_of(" \t");
    x = b == std::string::npos ? "" : x.substr(b);
  };
  strip(rest);
  while (!rest.empty() && (rest[0] == '&' || rest[0] == '!')) {
    const auto end = rest.find_first_of(" \t,");  // yaml-cpp ends an anchor or tag at a comma
    rest = end == std::string::npos ? "" : rest.substr(end);
    strip(rest);
  }
  return rest;
}

}  // namespace

void refuse_parser_hangs(const std::string& text, const std::string& where) {
  bool at_start = true;  // before the first content of a document
  std::size_t line_no = 0, pos = 0;
  while (pos <= text.size()) {
    const auto nl = text.find('\n', pos);
    std::string line = text.substr(pos, nl == std::string::npos ? std::string::npos : nl - pos);
    pos = nl == std::string::npos ? text.size() + 1 : nl + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const bool marker =
        line.rfind("---", 0) == 0 && (line.size() == 3 || line[3] == ' ' || line[3] == '\t');
    if (marker || line.rfind("...", 0) == 0) {
      at_start = true;
      if (!marker) continue;
      line = line.substr(3);
    }
    if (!at_start) continue;
    const std::string rest = after_properties(line);
    if (rest.empty() || rest[0] == '#' || (rest[0] == '%' && line[0] == '%')) continue;
    if (rest[0] == ',')
      throw InputError(
          where,
          fmt::format("not valid YAML (line {}): a document cannot start with ','", line_no));
    at_start = false;
  }
}

bool plain_flow_text(const std::string& t) {
  const auto plain = [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '+' ||
           c == '-';
  };
  std::size_t i = 0;
  const auto spaces = [&] {
    while (i < t.size() && t[i] == ' ') ++i;
  };
  const auto scalar = [&] {
    const std::size_t b = i;
    while (i < t.size() && plain(t[i])) ++i;
    return i > b;
  };
  if (t.size() > 4096) return false;
  spaces();
  if (i < t.size() && t[i] == '[') {
    ++i;
    do {
      spaces();
      if (!scalar()) return false;
      spaces();
    } while (i < t.size() && t[i] == ',' && ++i);
    if (i >= t.size() || t[i] != ']') return false;
    ++i;
  } else if (!scalar()) {
    return false;
  }
  spaces();
  return i == t.size();
}

namespace {

// fork() is safe only in a single-threaded process: the child of a multi-threaded one may call
// only async-signal-safe functions (POSIX), and a parser that allocates can block forever on a
// lock another thread held at the fork (seen under AddressSanitizer in `sweep run --threads 2`).
// Threads are compared with those the process had at start-up (a sanitizer's own RSS-limit thread
// is there before main and takes no parser locks).
int thread_count() {
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);)
    if (line.rfind("Threads:", 0) == 0) return std::atoi(line.c_str() + 8);
  return -1;
}
const int kThreadsAtStart = thread_count();
bool single_threaded() {
  const int n = thread_count();
  return n > 0 && n <= std::max(1, kThreadsAtStart);
}

// yaml-cpp 0.7 also loops on other malformed text (the fuzzer finds more): the text is parsed
// first in a child process limited to 2 s of CPU (and 2 GiB of memory outside sanitizer builds,
// whose shadow memory needs more); only text that parses there is parsed in this process.
void parse_in_child_first(const std::string& text, const std::string& where) {
  // Multi-threaded callers (sweep tasks, tune-each after its first search) parse directly, as when fork() fails; the known
  // parser hangs are refused before this in every process (refuse_parser_hangs).
  if (plain_flow_text(text) || !single_threaded()) return;
  const pid_t pid = fork();
  if (pid < 0) return;  // no child: parse directly
  if (pid == 0) {
    const rlimit cpu{2, 2};
    setrlimit(RLIMIT_CPU, &cpu);
#if !defined(__SANITIZE_ADDRESS__) && !(defined(__has_feature) && __has_feature(address_sanitizer))
    const rlimit mem{2UL << 30, 2UL << 30};
    setrlimit(RLIMIT_AS, &mem);
#endif
    try {
      (void)YAML::LoadAll(text);
    } catch (...) {}
    _exit(0);
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {}
  if (WIFSIGNALED(status))
    throw InputError(where,
                     "not valid YAML: the parser did not finish within 2 s of CPU time and "
                     "2 GiB (yaml-cpp loops on some malformed text)");
}

}  // namespace

YAML::Node parse_yaml_text(const std::string& text, const std::string& path) {
  enforce_limit(kMaxInputBytes, static_cast<double>(text.size()), path);
  refuse_parser_hangs(text, path);
  parse_in_child_first(text, path);
  std::vector<YAML::Node> docs;
  try {
    docs = YAML::LoadAll(text);
  } catch (const YAML::Exception& e) {
    throw InputError(path, fmt::format("not valid YAML (line {}, column {}): {}", e.mark.line + 1,
                                       e.mark.column + 1, e.msg));
  }
  if (docs.size() > 1)
    throw InputError(
        path, fmt::format("holds {} YAML documents (separated by ---); expected one", docs.size()));
  YAML::Node doc = docs.empty() ? YAML::Node() : docs[0];
  check_yaml_tree(doc, path);
  return doc;
}

bool YamlReader::boolean(const std::string& key, bool fallback) {
  mark(key);
  bool v = fallback;
  if (has(key)) {
    try {
      v = node_[key].as<bool>();
    } catch (const YAML::Exception&) {
      fail(key, "expected true or false");
    }
  }
  resolved_[key] = v;
  return v;
}

std::string YamlReader::choice(const std::string& key, const std::vector<std::string>& allowed,
                               std::optional<std::string> fallback) {
  mark(key);
  const std::string list = join(allowed);
  std::string v;
  if (!has(key)) {
    if (!fallback) fail(key, "missing; expected one of: " + list);
    v = *fallback;
  } else {
    if (!node_[key].IsScalar()) fail(key, "expected one of: " + list);
    v = node_[key].Scalar();
    if (std::find(allowed.begin(), allowed.end(), v) == allowed.end()) {
      fail(key,
           "unknown value '" + v + "'" + did_you_mean(v, allowed) + "; expected one of: " + list);
    }
  }
  resolved_[key] = v;
  return v;
}

std::string YamlReader::text(const std::string& key, std::optional<std::string> fallback) {
  mark(key);
  std::string v;
  if (!has(key)) {
    if (!fallback) fail(key, "missing; expected a name");
    v = *fallback;
  } else {
    if (!node_[key].IsScalar()) fail(key, "expected a single word (a name)");
    v = node_[key].Scalar();
  }
  resolved_[key] = v;
  return v;
}

std::pair<std::string, bool> YamlReader::angle_key(const std::string& key, bool allow_deg,
                                                   const std::string& what) {
  mark(key);
  const std::string deg = key + "_deg";
  if (allow_deg) mark(deg);
  const bool plain = has(key), in_deg = allow_deg && has(deg);
  if (plain && in_deg) fail(key, "given both as '" + key + "' and '" + deg + "'; keep one");
  if (!plain && !in_deg)
    fail(key, allow_deg ? "missing (give '" + key + "' in rad or '" + deg + "' in degrees)"
                        : "missing required " + what);
  return {plain ? key : deg, in_deg};
}

Eigen::VectorXd YamlReader::list(const std::string& key, int size, Sign sign, bool allow_deg,
                                 const std::string& per) {
  const auto [k, in_deg] = angle_key(key, allow_deg, "list");
  const YAML::Node n = node_[k];
  if (!n.IsSequence())
    fail(k, size < 0 ? std::string("expected a list of numbers, e.g. [1, 2]")
                     : "expected a list of " + std::to_string(size) + " numbers, e.g. [" +
                           std::string(size > 1 ? "1, 2" : "1") + (size > 2 ? ", ..." : "") + "]");
  if (size < 0) size = static_cast<int>(n.size());  // any length (the caller checks it)
  if (static_cast<int>(n.size()) != size)
    fail(k, "expected " + std::to_string(size) + " entries, got " + std::to_string(n.size()) + per);
  Eigen::VectorXd v(size);
  for (int i = 0; i < size; ++i) v(i) = scalar(n[i], k + "[" + std::to_string(i) + "]", sign);
  if (in_deg) v *= M_PI / 180.0;
  resolved_[key] = std::vector<double>(v.data(), v.data() + size);
  return v;
}

Eigen::VectorXd YamlReader::list(const std::string& key, int size, const Eigen::VectorXd& fallback,
                                 Sign sign, bool allow_deg, const std::string& per) {
  if (has(key) || (allow_deg && has(key + "_deg"))) return list(key, size, sign, allow_deg, per);
  mark(key);
  if (allow_deg) mark(key + "_deg");
  resolved_[key] = std::vector<double>(fallback.data(), fallback.data() + fallback.size());
  return fallback;
}

Eigen::MatrixXd YamlReader::rows(const std::string& key, int size, int max_rows, Sign sign,
                                 bool allow_deg, const std::string& per) {
  const auto [k, in_deg] = angle_key(key, allow_deg, "list of lists");
  const YAML::Node n = node_[k];
  const std::string example = "[[1, 2], [3, 4]]";
  if (!n.IsSequence() || n.size() == 0)
    fail(k, "expected a list of lists of numbers, e.g. " + example);
  if (n.size() > static_cast<std::size_t>(max_rows))
    fail(k, fmt::format("expected at most {} lists, got {}", max_rows, n.size()));
  const int count = static_cast<int>(n.size());
  Eigen::MatrixXd m(count, std::max(size, 0));
  std::vector<std::vector<double>> resolved;
  for (int r = 0; r < count; ++r) {
    const std::string at = fmt::format("{}[{}]", k, r);
    const YAML::Node row = n[r];
    if (!row.IsSequence())
      fail(at, "expected a list of " + std::to_string(size) + " numbers, e.g. " + example);
    if (static_cast<int>(row.size()) != size)
      fail(at, "expected " + std::to_string(size) + " entries, got " + std::to_string(row.size()) +
                   per);
    for (int i = 0; i < size; ++i) m(r, i) = scalar(row[i], fmt::format("{}[{}]", at, i), sign);
    if (in_deg) m.row(r) *= M_PI / 180.0;
    resolved.emplace_back();
    for (int i = 0; i < size; ++i) resolved.back().push_back(m(r, i));
  }
  resolved_[key] = resolved;
  return m;
}

void YamlReader::skip(const std::string& key) { mark(key); }

void YamlReader::finish(const std::vector<std::string>& also_known) const {
  if (!node_ || !node_.IsMap()) return;
  std::vector<std::string> known(read_.begin(), read_.end());
  known.insert(known.end(), also_known.begin(), also_known.end());
  for (const auto& kv : node_) {
    if (!kv.first.IsScalar()) fail("", "a key must be a plain name, not a list or a mapping");
    const std::string key = kv.first.Scalar();
    if (read_.count(key) ||
        std::find(also_known.begin(), also_known.end(), key) != also_known.end())
      continue;
    fail(key, "unknown key" + did_you_mean(key, known) + "; known keys here: " +
                  join(std::vector<std::string>(read_.begin(), read_.end())));
  }
}

void apply_override(YAML::Node& root, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError("--set " + assignment, "expected key.path=value, e.g. controller.sigma=100");
  const std::string path = assignment.substr(0, eq), text = assignment.substr(eq + 1);
  std::vector<std::string> keys;
  std::size_t start = 0;
  while (true) {
    const auto dot = path.find('.', start);
    keys.push_back(path.substr(start, dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  for (const auto& k : keys)
    if (k.empty()) throw InputError("--set " + assignment, "empty key in path '" + path + "'");
  YAML::Node value;
  refuse_parser_hangs(text, "--set " + path);
  parse_in_child_first(text, "--set " + path);
  try {
    value = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError("--set " + path, "value '" + text + "' is not valid YAML: " + e.msg);
  }
  YAML::Node cur = root;
  for (std::size_t i = 0; i + 1 < keys.size(); ++i) {
    if (cur[keys[i]] && !cur[keys[i]].IsMap() && !cur[keys[i]].IsNull())
      throw InputError("--set " + path, "'" + keys[i] + "' is not a section");
    if (!cur[keys[i]] || cur[keys[i]].IsNull()) cur[keys[i]] = YAML::Node(YAML::NodeType::Map);
    YAML::Node next = cur[keys[i]];
    cur.reset(next);
  }
  const std::string& last = keys.back();
  const std::string suffix = "_deg";
  if (last.size() > suffix.size() &&
      last.compare(last.size() - suffix.size(), suffix.size(), suffix) == 0)
    cur.remove(last.substr(0, last.size() - suffix.size()));
  else
    cur.remove(last + suffix);
  cur[last] = value;
}

YAML::Node to_yaml(const nlohmann::ordered_json& j) {
  YAML::Node n;
  if (j.is_object()) {
    n = YAML::Node(YAML::NodeType::Map);
    for (auto it = j.begin(); it != j.end(); ++it) n[it.key()] = to_yaml(it.value());
  } else if (j.is_array()) {
    n = YAML::Node(YAML::NodeType::Sequence);
    for (const auto& v : j) n.push_back(to_yaml(v));
    n.SetStyle(YAML::EmitterStyle::Flow);
  } else if (j.is_boolean()) {
    n = j.get<bool>();
  } else if (j.is_number_integer()) {
    n = j.get<long>();
  } else if (j.is_number()) {
    n = j.get<double>();
  } else if (j.is_string()) {
    n = j.get<std::string>();
  }
  return n;
}

std::string emit_yaml(const nlohmann::ordered_json& j) {
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << to_yaml(j);
  return std::string(out.c_str()) + "\n";
}

std::vector<std::string> string_list(YamlReader& r, const YAML::Node& doc, const std::string& key) {
  r.skip(key);
  std::vector<std::string> out;
  const YAML::Node n = doc[key];
  if (!n || n.IsNull()) return out;
  if (!n.IsSequence()) r.fail(key, "expected a list of key.path=value overrides");
  for (const auto& e : n) {
    if (!e.IsScalar()) r.fail(key, "expected a list of key.path=value overrides");
    out.push_back(e.Scalar());
  }
  return out;
}

}  // namespace armctl::io
