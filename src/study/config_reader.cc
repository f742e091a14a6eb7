#include "ambsynth/study/config_reader.h"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <limits>
#include <set>
#include <stdexcept>

namespace ambsynth {

MapReader::MapReader(const ConfigNode& node, std::string what)
    : node_(node), what_(std::move(what)) {
  if (!node_.IsMap()) {
    throw InputError(node_.mark(), fmt::format("{} must be a mapping of keys to values", what_), "",
                     node_.Describe());
  }
}

bool MapReader::Has(const std::string& key) const {
  const ConfigNode* n = node_.Find(key);
  return n && !n->IsNull();
}

const ConfigNode* MapReader::Node(const std::string& key) {
  known_.insert(key);
  const ConfigNode* n = node_.Find(key);
  return (n && !n->IsNull()) ? n : nullptr;
}

const ConfigNode& MapReader::RequiredNode(const std::string& key) {
  const ConfigNode* n = Node(key);
  if (!n) {
    // A misspelled required key would otherwise only surface as "missing":
    // point at a not-yet-read key that is a near miss of it.
    for (const auto& [k, v] : node_.entries()) {
      if (key.size() < 3 || known_.count(k)) continue;
      const int d = EditDistance(k, key);
      if (d > 2 || d > static_cast<int>(key.size()) / 3) continue;
      const SourceMark* km = node_.KeyMark(k);
      throw InputError(
          km ? *km : v.mark(),
          fmt::format("{}: unknown key; did you mean the required key '{}'?", what_, key), k,
          v.Describe());
    }
    throw InputError(node_.mark(), fmt::format("{}: missing required key", what_), key);
  }
  return *n;
}

void MapReader::Fail(const std::string& key, const std::string& message) const {
  const ConfigNode* n = node_.Find(key);
  if (n) throw InputError(n->mark(), fmt::format("{}: {}", what_, message), key, n->Describe());
  throw InputError(node_.mark(), fmt::format("{}: {}", what_, message), key);
}

const ConfigNode& MapReader::ScalarNode(const std::string& key) {
  const ConfigNode& n = RequiredNode(key);
  if (!n.IsScalar()) Fail(key, "expected a single value");
  return n;
}

namespace {
thread_local OverrideReads* t_override_reads = nullptr;
}  // namespace

OverrideReads::OverrideReads() : outer_(t_override_reads) { t_override_reads = this; }

OverrideReads::~OverrideReads() {
  t_override_reads = outer_;
  if (outer_) outer_->reads_.insert(outer_->reads_.end(), reads_.begin(), reads_.end());
}

void OverrideReads::Record(OverrideRead r) {
  if (t_override_reads) t_override_reads->reads_.push_back(std::move(r));
}

// Dimensions whose SI unit is not the one engineers habitually type: speeds
// (rpm), frequencies (Hz), lengths and areas (mm, mm^2), times (ms), moduli
// (GPa), stiffnesses (N/um), damping, inductances (mH). A bare current,
// voltage, force or mass is read as typed, without a warning.
namespace {
bool HabituallyNonSi(const Dimension& d) {
  for (const Dimension& h :
       {dim::Frequency(), dim::Length(), dim::Area(), dim::Time(), dim::Pressure(),
        dim::Stiffness(), dim::Damping(), dim::RotStiffness(), dim::RotDamping(), dim::Inductance(),
        dim::Density(), dim::MassLength()})
    if (d == h) return true;
  return false;
}
}  // namespace

std::vector<std::string> BareNumberWarnings(const std::vector<OverrideRead>& reads) {
  std::vector<std::string> out;
  std::set<std::string> seen;
  for (const OverrideRead& r : reads) {
    if (!r.user || !r.bare || !HabituallyNonSi(r.dimension)) continue;
    if (!seen.insert(r.path + "=" + r.value).second) continue;
    const double v = ParseQuantityAs(r.value, r.dimension);
    const std::string si = SiUnitText(r.dimension);
    std::string also, hint;
    if (r.dimension == dim::Frequency()) {
      also = fmt::format(" ({:.6g} rpm; {:.6g} Hz)", RadPerSecToRpm(v), RadPerSecToHz(v));
      hint = fmt::format(" ('{} rpm')", r.value);
    } else if (r.dimension == dim::Length()) {
      also = fmt::format(" ({:.6g} mm)", v * 1e3);
      hint = fmt::format(" ('{} mm')", r.value);
    }
    out.push_back(fmt::format(
        "--set {}={} has no unit: read in SI as {} {}{}; write the unit{} to mean another", r.path,
        r.value, r.value, si, also, hint));
  }
  return out;
}

double ScalarQuantity(const ConfigNode& n, const std::string& key, const Dimension& d) {
  if (!n.IsScalar()) throw InputError(n.mark(), "expected a single value", key, n.Describe());
  try {
    const double v = ParseQuantityAs(n.scalar(), d);
    if (!n.override_path().empty())
      OverrideReads::Record(
          {n.override_path(), n.scalar(), d, n.user_override(), IsBareNumber(n.scalar())});
    return v;
  } catch (const std::invalid_argument& e) {
    throw InputError(n.mark(), e.what(), key, n.scalar());
  }
}

int ScalarInt(const ConfigNode& n, const std::string& key) {
  if (!n.IsScalar()) throw InputError(n.mark(), "expected an integer", key, n.Describe());
  const std::string& s = n.scalar();
  char* end = nullptr;
  errno = 0;
  long v = std::strtol(s.c_str(), &end, 10);
  if (s.empty() || *end != '\0') throw InputError(n.mark(), "expected an integer", key, s);
  if (errno == ERANGE || v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max())
    throw InputError(n.mark(), "integer out of range", key, s);
  return static_cast<int>(v);
}

std::string ScalarString(const ConfigNode& n, const std::string& key) {
  if (!n.IsScalar()) throw InputError(n.mark(), "expected a text value", key, n.Describe());
  return n.scalar();
}

const ConfigNode& RequireSeq(const ConfigNode& n, const std::string& key) {
  if (!n.IsSeq()) throw InputError(n.mark(), "expected a list", key, n.Describe());
  return n;
}

const ConfigNode& RequireMap(const ConfigNode& n, const std::string& key) {
  if (!n.IsMap()) throw InputError(n.mark(), "expected a mapping", key, n.Describe());
  return n;
}

double MapReader::Quantity(const std::string& key, const Dimension& d) {
  return ScalarQuantity(ScalarNode(key), key, d);
}

double MapReader::Quantity(const std::string& key, const Dimension& d, double fallback) {
  return Node(key) ? Quantity(key, d) : fallback;
}

std::optional<double> MapReader::OptionalQuantity(const std::string& key, const Dimension& d) {
  if (!Node(key)) return std::nullopt;
  return Quantity(key, d);
}

double MapReader::Positive(const std::string& key, const Dimension& d) {
  double v = Quantity(key, d);
  if (!(v > 0.0)) Fail(key, "must be positive");
  return v;
}

double MapReader::Positive(const std::string& key, const Dimension& d, double fallback) {
  return Node(key) ? Positive(key, d) : fallback;
}

double MapReader::NonNegative(const std::string& key, const Dimension& d, double fallback) {
  if (!Node(key)) return fallback;
  double v = Quantity(key, d);
  if (v < 0.0) Fail(key, "must not be negative");
  return v;
}

int MapReader::Int(const std::string& key) { return ScalarInt(ScalarNode(key), key); }
int MapReader::Int(const std::string& key, int fallback) { return Node(key) ? Int(key) : fallback; }

bool MapReader::Bool(const std::string& key, bool fallback) {
  if (!Node(key)) return fallback;
  const std::string s = ScalarNode(key).scalar();
  if (s == "true" || s == "yes" || s == "on") return true;
  if (s == "false" || s == "no" || s == "off") return false;
  Fail(key, "expected true or false");
}

std::string MapReader::String(const std::string& key) { return ScalarString(ScalarNode(key), key); }
std::string MapReader::String(const std::string& key, const std::string& fallback) {
  return Node(key) ? String(key) : fallback;
}

std::string MapReader::Choice(const std::string& key, const std::vector<std::string>& choices,
                              const std::string& fallback) {
  if (!Node(key)) return fallback;
  std::string v = String(key);
  for (const auto& c : choices)
    if (c == v) return v;
  std::string list;
  for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
  std::string hint = ClosestMatch(v, choices);
  Fail(key, fmt::format("must be one of {}{}", list,
                        hint.empty() ? "" : fmt::format("; did you mean '{}'?", hint)));
}

void MapReader::Finish() const {
  std::vector<std::string> known(known_.begin(), known_.end());
  for (const auto& [key, value] : node_.entries()) {
    if (known_.count(key)) continue;
    const SourceMark* km = node_.KeyMark(key);
    std::string hint = ClosestMatch(key, known);
    throw InputError(km ? *km : value.mark(),
                     fmt::format("{}: unknown key{}", what_,
                                 hint.empty() ? "" : fmt::format("; did you mean '{}'?", hint)),
                     key, value.Describe());
  }
}

namespace {
const ConfigNode* FindField(const ConfigNode& n, const std::string& field) {
  if (n.IsMap()) {
    if (const ConfigNode* v = n.Find(field)) return v;
    for (const auto& [k, v] : n.entries())
      if (const ConfigNode* f = FindField(v, field)) return f;
  } else if (n.IsSeq()) {
    for (const auto& v : n.items())
      if (const ConfigNode* f = FindField(v, field)) return f;
  }
  return nullptr;
}
}  // namespace

void ThrowAtField(const std::invalid_argument& e, const ConfigNode& node, const std::string& what) {
  const std::string msg = e.what();
  const size_t colon = msg.find(": ");
  const std::string field = colon == std::string::npos ? "" : msg.substr(0, colon);
  const std::string why = colon == std::string::npos ? msg : msg.substr(colon + 2);
  const std::string text = fmt::format("{}: {} {}", what, field, why);
  if (const ConfigNode* v = field.empty() ? nullptr : FindField(node, field))
    throw InputError(v->mark(), text, field, v->Describe());
  throw InputError(node.mark(), text, field);
}

std::vector<double> ParseGrid(const ConfigNode& n, const std::string& key, const Dimension& d,
                              const std::string& what) {
  std::vector<double> out;
  // A range {from, to, points, scale[, refine]}, appended to `v`.
  std::function<void(const ConfigNode&, std::vector<double>&, bool)> range =
      [&](const ConfigNode& m, std::vector<double>& v, bool top) {
        MapReader r(m, what + "." + key);
        const double from = r.Quantity("from", d);
        const double to = r.Quantity("to", d);
        const int points = r.Int("points");
        const std::string scale = r.Choice("scale", {"linear", "log"}, "linear");
        std::vector<double> extra;  // refine: denser ranges inside the grid
        if (const ConfigNode* rf = top ? r.Node("refine") : nullptr) {
          if (!rf->IsSeq())
            throw InputError(rf->mark(), fmt::format("{}.refine: a list of ranges", what), "refine",
                             rf->Describe());
          for (const auto& item : rf->items()) {
            if (!item.IsMap())
              throw InputError(
                  item.mark(),
                  fmt::format("{}.refine: each item is a range {{from, to, points}}", what),
                  "refine", item.Describe());
            range(item, extra, false);
          }
        }
        r.Finish();
        if (points < 1) r.Fail("points", "must be at least 1");
        if (points > 100000) r.Fail("points", "is unreasonably large (more than 100000)");
        if (to < from) r.Fail("to", "must not be below 'from'");
        if (scale == "log" && from <= 0) r.Fail("from", "must be positive on a log scale");
        std::vector<double> own;
        for (int i = 0; i < points; ++i) {
          const double t = points == 1 ? 0.0 : static_cast<double>(i) / (points - 1);
          own.push_back(scale == "log" ? from * std::pow(to / from, t) : from + t * (to - from));
        }
        if (!extra.empty()) {
          own.insert(own.end(), extra.begin(), extra.end());
          std::sort(own.begin(), own.end());
        }
        // A point two ranges share (to rounding) is taken once.
        for (double x : own)
          if (v.empty() || !(std::abs(x - v.back()) <= 1e-12 * std::abs(x))) v.push_back(x);
      };
  if (n.IsSeq()) {
    // Values and ranges, e.g. [{from: 0 rpm, to: 600 rpm, points: 61}, 20000 rpm].
    for (const auto& item : n.items()) {
      if (item.IsMap())
        range(item, out, false);
      else
        out.push_back(ScalarQuantity(item, key, d));
    }
  } else if (n.IsScalar()) {
    out.push_back(ScalarQuantity(n, key, d));
  } else {
    range(n, out, true);
  }
  if (out.empty()) throw InputError(n.mark(), fmt::format("{}: empty list", what), key);
  for (size_t i = 1; i < out.size(); ++i)
    if (out[i] < out[i - 1])
      throw InputError(n.mark(), fmt::format("{}: values must be ascending", what), key,
                       n.Describe());
  return out;
}

}  // namespace ambsynth
