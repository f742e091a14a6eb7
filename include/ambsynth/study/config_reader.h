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

/// An override's value read as a quantity: what the schema learnt about it.
struct OverrideRead {
  std::string path;     ///< the override's path as given
  std::string value;    ///< its text
  Dimension dimension;  ///< the dimension the schema read it in
  bool user = false;    ///< --set / --set-file (not an engine variable)
  bool bare = false;    ///< a number without a unit
};

/// Collects the OverrideReads made by ScalarQuantity on this thread while it
/// lives. Scopes nest: an inner scope's reads are handed to the outer one
/// when it ends. ParseStudy turns a user's bare numbers into input warnings
/// (BareNumberWarnings); the sweep engine learns the dimension of each
/// variable's path from its own scope.
class OverrideReads {
 public:
  OverrideReads();
  ~OverrideReads();
  OverrideReads(const OverrideReads&) = delete;
  OverrideReads& operator=(const OverrideReads&) = delete;
  const std::vector<OverrideRead>& reads() const { return reads_; }
  /// Records `r` in the innermost scope of this thread (none: dropped).
  static void Record(OverrideRead r);

 private:
  std::vector<OverrideRead> reads_;
  OverrideReads* outer_;
};

/// One warning per user override given as a bare number where the schema
/// reads a quantity whose SI unit is not the habitual one (speeds,
/// frequencies, lengths, areas, times, moduli, stiffness and damping,
/// inductances, densities, imbalances; not currents, voltages, forces or
/// masses), spelling out the SI reading, e.g.
///   "--set analyses.closed_loop.speeds.to=15000 has no unit: read in SI as
///    15000 rad/s (143,239 rpm; 2387 Hz); write the unit ('15000 rpm') to
///    mean another".
/// A bare number is SI everywhere (a study file's values too); on the command
/// line, where values are typed in a hurry and no neighbouring line shows the
/// convention, the reading is said aloud. Duplicates are merged.
std::vector<std::string> BareNumberWarnings(const std::vector<OverrideRead>& reads);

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
/// {from, to, points, scale: linear | log, refine: [{from, to, points}, ...]}
/// (refine: denser ranges merged into the grid where a response is sharp;
/// `--set ...speeds.points=N` still coarsens the base grid), or a list mixing
/// values and ranges; an end two ranges share is taken once; ascending, in SI
/// of `d`. `what` names the mapping in messages ("analyses.campbell").
std::vector<double> ParseGrid(const ConfigNode& n, const std::string& key, const Dimension& d,
                              const std::string& what);

/// Requires a sequence (error otherwise).
const ConfigNode& RequireSeq(const ConfigNode& n, const std::string& key);
/// Requires a mapping.
const ConfigNode& RequireMap(const ConfigNode& n, const std::string& key);

}  // namespace ambsynth
