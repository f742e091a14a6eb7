#include "ambsynth/rotor/matrix_import.h"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "ambsynth/core/files.h"

namespace ambsynth {

namespace {
[[noreturn]] void Bad(const std::string& path, int line, const std::string& msg) {
  throw std::invalid_argument(fmt::format("{}:{}: {}", path, line, msg));
}

// An imported model: at most 1e6 rows (250,000 nodes) and 256 MiB of text
// (a dense 1000-DOF matrix is about 30 MB).
constexpr long kMaxImportDim = 1000000;
constexpr std::uintmax_t kMaxImportBytes = std::uintmax_t{256} << 20;
}  // namespace

SparseMatrixD ReadMatrixMarket(const std::string& path) {
  CheckInputFile(path, kMaxImportBytes);
  std::error_code size_ec;
  const std::uintmax_t bytes = std::filesystem::file_size(path, size_ec);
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
  }
  if (rows <= 0 || cols <= 0 || rows > kMaxImportDim || cols > kMaxImportDim)
    Bad(path, ln, fmt::format("bad matrix size {} x {} (at most {} rows and columns)", rows, cols,
                              kMaxImportDim));
  if (!coordinate) nnz = rows * cols;  // both <= 1e6: no overflow
  if (nnz < 0 || static_cast<double>(nnz) > static_cast<double>(rows) * static_cast<double>(cols))
    Bad(path, ln, fmt::format("bad entry count {} for a {} x {} matrix", nnz, rows, cols));
  // Every entry takes at least two bytes of text: the file bounds what to reserve.
  const long can_hold = size_ec ? 0 : static_cast<long>(bytes / 2);
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(static_cast<size_t>(std::min(nnz, can_hold)) * (symmetric ? 2 : 1));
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
  CheckInputFile(path, kMaxImportBytes);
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
