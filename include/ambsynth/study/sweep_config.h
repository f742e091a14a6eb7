// The study's `sweep` block (schema and semantics: engine/sweep.h).
#pragma once

#include <string>
#include <vector>

#include "ambsynth/study/config_tree.h"

namespace ambsynth {

struct SweepVariable {
  std::string name;
  std::vector<std::string> paths;
  std::vector<double> values;  ///< grid values (grid/list) or [lo, hi] (lhs)
  bool log_scale = false;
  bool integer = false;
  SourceMark mark;
};

struct SweepSpec {
  bool enabled = false;
  std::string method = "grid";
  int seed = 1;
  int samples = 0;
  std::vector<SweepVariable> variables;
  std::vector<std::vector<double>> list;  ///< method list: rows of values in variable order
};

/// Parses `sweep` (variables' paths are checked against the study by the caller).
SweepSpec ParseSweep(const ConfigNode& node);

}  // namespace ambsynth
