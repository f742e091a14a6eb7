#include "ambsynth/rotor/matrix_import.h"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace ambsynth {

namespace {
[[noreturn]] void Bad(const std::string& path, int line, const std::string& msg) {
  throw std::invalid_argument(fmt::format("{}:{}: {}", path, line, msg));
}
}  // namespace

SparseMatrixD ReadMatrixMarket(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(fmt::format("{}: cannot open file", path));
  std::string line;
  int ln = 0;
  if (!std::getline(in, line)) Bad(path, 1, "empty file");
  ++ln;
  std::string lower = line;
  std::transform(lower.begin(), lower.end(), lower.begin(), ::tolower);
  if (lower.rfind("%%matrixmarket", 0) != 0) Bad(path, ln, "missing %%MatrixMarket header");
  const bool coordinate = lower.find("coordinate") != std::string::npos;
  const bool array = lower.find("array") != std::string::npos;
  const bool symmetric = lower.find("symmetric") != std::string::npos;
  const bool skew = lower.find("skew-symmetric") != std::string::npos;
  if (lower.find("real") == std::string::npos && lower.find("integer") == std::string::npos)
    Bad(path, ln, "only real matrices are supported");
  if (!coordinate && !array) Bad(path, ln, "expected 'coordinate' or 'array' format");
  while (std::getline(in, line)) {
    ++ln;
    if (!line.empty() && line[0] != '%') break;
  }
  std::istringstream hs(line);
  long rows = 0, cols = 0, nnz = 0;
  if (coordinate) {
    if (!(hs >> rows >> cols >> nnz)) Bad(path, ln, "expected 'rows cols entries'");
  } else {
    if (!(hs >> rows >> cols)) Bad(path, ln, "expected 'rows cols'");
    nnz = rows * cols;
  }
  if (rows <= 0 || cols <= 0 || nnz < 0) Bad(path, ln, "bad matrix size");
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(static_cast<size_t>(nnz) * (symmetric ? 2 : 1));
  for (long k = 0; k < nnz; ++k) {
    if (!std::getline(in, line)) Bad(path, ln, fmt::format("expected {} entries, got {}", nnz, k));
    ++ln;
    std::istringstream ls(line);
    long i = 0, j = 0;
    double v = 0.0;
    if (coordinate) {
      if (!(ls >> i >> j >> v)) Bad(path, ln, "expected 'row col value'");
    } else {
      if (!(ls >> v)) Bad(path, ln, "expected a value");
      i = k % rows + 1;
      j = k / rows + 1;
    }
    if (i < 1 || i > rows || j < 1 || j > cols) Bad(path, ln, "index out of range");
    t.emplace_back(i - 1, j - 1, v);
    if ((symmetric || skew) && i != j) t.emplace_back(j - 1, i - 1, skew ? -v : v);
  }
  SparseMatrixD m(rows, cols);
  m.setFromTriplets(t.begin(), t.end());
  return m;
}

void WriteMatrixMarket(const std::string& path, const SparseMatrixD& m) {
  std::ofstream out(path);
  if (!out) throw std::invalid_argument(fmt::format("{}: cannot write file", path));
  out << "%%MatrixMarket matrix coordinate real general\n";
  out << m.rows() << ' ' << m.cols() << ' ' << m.nonZeros() << '\n';
  for (int k = 0; k < m.outerSize(); ++k)
    for (SparseMatrixD::InnerIterator it(m, k); it; ++it)
      out << fmt::format("{} {} {:.17g}\n", it.row() + 1, it.col() + 1, it.value());
}

std::vector<std::pair<int, int>> ReadDofMap(const std::string& path, int* nodes) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(fmt::format("{}: cannot open file", path));
  std::string line;
  int ln = 0;
  std::vector<std::pair<int, int>> map;
  *nodes = 0;
  while (std::getline(in, line)) {
    ++ln;
    if (line.empty() || line[0] == '#') continue;
    if (ln == 1 && line.rfind("node", 0) == 0) continue;
    auto comma = line.find(',');
    if (comma == std::string::npos) Bad(path, ln, "expected 'node,dof'");
    int node = 0;
    try {
      node = std::stoi(line.substr(0, comma));
    } catch (...) {
      Bad(path, ln, "bad node number");
    }
    std::string dof = line.substr(comma + 1);
    while (!dof.empty() && (dof.back() == '\r' || dof.back() == ' ')) dof.pop_back();
    while (!dof.empty() && dof.front() == ' ') dof.erase(dof.begin());
    int d = -1;
    if (dof == "x") d = kDofX;
    if (dof == "y") d = kDofY;
    if (dof == "a" || dof == "rx") d = kDofA;
    if (dof == "b" || dof == "ry") d = kDofB;
    if (d < 0) Bad(path, ln, fmt::format("unknown dof '{}' (expected x, y, a or b)", dof));
    if (node < 1) Bad(path, ln, "node numbers start at 1");
    map.emplace_back(node - 1, d);
    *nodes = std::max(*nodes, node);
  }
  return map;
}

}  // namespace ambsynth
