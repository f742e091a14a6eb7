#include "ambsynth/report/export.h"

#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "ambsynth/core/units.h"
#include "ambsynth/report/run_output.h"
#include "ambsynth/rotor/matrix_import.h"
#include "ambsynth/study/runner.h"

namespace ambsynth {

namespace fs = std::filesystem;

namespace {

nlohmann::json Signals(const std::vector<SignalInfo>& list) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& s : list) a.push_back({{"name", s.name}, {"unit", s.unit}, {"block", s.block}});
  return a;
}

SparseMatrixD Sparse(const Eigen::MatrixXd& m) { return m.sparseView(0.0, 0.0); }

}  // namespace

void ExportClosedLoop(const std::string& dir, const Study& study, double speed) {
  if (study.controllers.empty())
    throw InputError(SourceMark{study.file, 0, 0},
                     "export: the study has no controllers (a closed loop needs them)",
                     "controllers");
  ClosedLoopSetup setup = MakeClosedLoopSetup(study);
  const ClosedLoopBlocks blocks = AssembleClosedLoop(setup.def, speed);
  const Descriptor d = ToDescriptor(blocks);
  const SparseStateSpace ss = ToStateSpace(d);
  ClosedLoopModalSolver solver(*setup.model, setup.def, setup.basis_K,
                               MakeClosedLoopOptions(study));
  if (!solver.ok())
    throw std::runtime_error("export: closed-loop basis failed: " + solver.message());
  Eigen::MatrixXd Br, Cr, Dr, T;
  const Eigen::MatrixXd Ar = solver.ReducedMatrix(speed, 0, &Br, &Cr, &Dr, &T);

  WriteStaged(dir, [&](const std::string& stage_dir) {
    const fs::path stage(stage_dir);
    fs::create_directories(stage / "analysis");
    WriteMatrixMarket((stage / "A.mtx").string(), ss.A);
    WriteMatrixMarket((stage / "B.mtx").string(), ss.B);
    WriteMatrixMarket((stage / "C.mtx").string(), ss.C);
    WriteMatrixMarket((stage / "D.mtx").string(), ss.D);
    nlohmann::json j;
    j["study"] = study.name;
    j["speed_rpm"] = RadPerSecToRpm(speed);
    j["form"] = "x' = A x + B u, y = C x + D u (SI units)";
    j["states"] = Signals(d.states);
    j["inputs"] = Signals(d.inputs);
    j["outputs"] = Signals(d.outputs);
    std::ofstream((stage / "index.json").string()) << j.dump(1) << '\n';

    WriteMatrixMarket((stage / "analysis" / "A.mtx").string(), Sparse(Ar));
    WriteMatrixMarket((stage / "analysis" / "B.mtx").string(), Sparse(Br));
    WriteMatrixMarket((stage / "analysis" / "C.mtx").string(), Sparse(Cr));
    WriteMatrixMarket((stage / "analysis" / "D.mtx").string(), Sparse(Dr));
    WriteMatrixMarket((stage / "analysis" / "T.mtx").string(), Sparse(T));
    const int m = solver.retained_modes();
    std::vector<SignalInfo> rs;
    for (int k = 0; k < m; ++k)
      rs.push_back({fmt::format("eta_scaled{}", k), "m*kg^0.5/s", "structure.modal"});
    for (int k = 0; k < m; ++k)
      rs.push_back({fmt::format("eta_rate{}", k), "m*kg^0.5/s", "structure.modal"});
    for (const auto& s : blocks.w_states) rs.push_back(s);
    nlohmann::json ja;
    ja["study"] = study.name;
    ja["speed_rpm"] = RadPerSecToRpm(speed);
    ja["form"] =
        "x_r' = A x_r + B u, y = C x_r + D u; x_full ~= T x_r with x_r = [S eta; eta'; w], q = Phi "
        "eta "
        "(Phi the M-orthonormal basis of the structure with nominal bearing stiffness)";
    ja["retained_modes"] = m;
    ja["states"] = Signals(rs);
    ja["inputs"] = Signals(d.inputs);
    ja["outputs"] = Signals(d.outputs);
    std::ofstream((stage / "analysis" / "index.json").string()) << ja.dump(1) << '\n';
  });
}

}  // namespace ambsynth
