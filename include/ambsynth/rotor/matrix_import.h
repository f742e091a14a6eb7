// Import of external FE matrices (Matrix Market) and their DOF map.
//
// Matrix Market: "%%MatrixMarket matrix coordinate real general|symmetric"
// (or "array real general"), 1-based indices. A symmetric file stores one
// triangle and is expanded. DOF map CSV: a header line `node,dof`, then one
// line per matrix row/column in order, node 1-based within the body and dof
// one of x, y, a, b (a = rotation about x, b = rotation about y).
// Both readers throw std::invalid_argument("path:line: ...") on bad input.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "ambsynth/rotor/rotor_model.h"

namespace ambsynth {

SparseMatrixD ReadMatrixMarket(const std::string& path);
void WriteMatrixMarket(const std::string& path, const SparseMatrixD& m);

/// Returns (node 0-based, dof index) per row; `nodes` gets the node count.
std::vector<std::pair<int, int>> ReadDofMap(const std::string& path, int* nodes);

}  // namespace ambsynth
