// Strict typed reading of ConfigNode mappings.
//
// A MapReader wraps one mapping; each Get* call marks its key as known.
// Finish() then rejects every key that no call asked for, with a "did you
// mean" hint from the known keys. Every error is an InputError at the
// offending node's file:line:col naming the key and the value.
#pragma once

#include <functional>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "ambsynth/core/units.h"
#include "ambsynth/study/config_tree.h"

namespace ambsynth {

class MapReader {
 public:
  /// `what` names the mapping in messages ("body 'rotor'", "analyses.campbell").
  MapReader(const ConfigNode& node, std::string what);

  bool Has(const std::string& key) const;
  const ConfigNode* Node(const std::string& key);  ///< nullptr when absent (marks known)
  const ConfigNode& RequiredNode(const std::string& key);

  /// Quantities in SI. `min_exclusive`/`min_inclusive` checks give
  /// "must be positive" style messages at the value.
  double Quantity(const std::string& key, const Dimension& d);
  double Quantity(const std::string& key, const Dimension& d, double fallback);
  std::optional<double> OptionalQuantity(const std::string& key, const Dimension& d);
  double Positive(const std::string& key, const Dimension& d);
  double Positive(const std::string& key, const Dimension& d, double fallback);
  double NonNegative(const std::string& key, const Dimension& d, double fallback);

  int Int(const std::string& key);
  int Int(const std::string& key, int fallback);
  bool Bool(const std::string& key, bool fallback);
  std::string String(const std::string& key);
  std::string String(const std::string& key, const std::string& fallback);
  /// One of `choices`; message lists them.
  std::string Choice(const std::string& key, const std::vector<std::string>& choices,
                     const std::string& fallback);

  /// Rejects unknown keys.
  void Finish() const;

  const ConfigNode& node() const { return node_; }
  const std::string& what() const { return what_; }
  /// Error at the value of `key` (or at the mapping when absent).
  [[noreturn]] void Fail(const std::string& key, const std::string& message) const;

 private:
  const ConfigNode& ScalarNode(const std::string& key);
  const ConfigNode& node_;
  std::string what_;
  std::set<std::string> known_;
};

/// Scalar helpers for list items.
double ScalarQuantity(const ConfigNode& n, const std::string& key, const Dimension& d);
int ScalarInt(const ConfigNode& n, const std::string& key);
std::string ScalarString(const ConfigNode& n, const std::string& key);

/// Turns a model-layer check std::invalid_argument("field: why") into an
/// InputError at the value of `field` in `node` (searched first among its own
/// keys, then depth-first in nested mappings and lists), or at `node` when no
/// such key exists. `what` prefixes the message ("actuator", "controller").
[[noreturn]] void ThrowAtField(const std::invalid_argument& e, const ConfigNode& node,
                               const std::string& what);

/// A speed, frequency or stiffness grid: a list of values, one value, or
/// {from, to, points, scale: linear | log}; ascending, in SI of `d`. `what`
/// names the mapping in messages ("analyses.campbell").
std::vector<double> ParseGrid(const ConfigNode& n, const std::string& key, const Dimension& d,
                              const std::string& what);

/// Requires a sequence (error otherwise).
const ConfigNode& RequireSeq(const ConfigNode& n, const std::string& key);
/// Requires a mapping.
const ConfigNode& RequireMap(const ConfigNode& n, const std::string& key);

}  // namespace ambsynth
