// Import of external FE matrices (Matrix Market + DOF map), the `000` seed's
// ANSYS workflow. Provenance: the imported matrices are ambsynth's own beam
// matrices written out, so the imported model must reproduce the native
// model's frequencies to rounding (1e-10 relative).
#include <gtest/gtest.h>

#include <fstream>

#include "ambsynth/analysis/modal.h"
#include "ambsynth/rotor/matrix_import.h"
#include "ambsynth/rotor/rotor_model.h"
#include "ambsynth/study/study_config.h"
#include "testutil/testutil.h"

namespace ambsynth {
namespace {

const char* kNativeStudy = R"(study: {name: native}
model:
  materials: [{name: steel, E: 200 GPa, nu: 0.3, density: 7800 kg/m^3}]
  bodies:
    - {name: shaft, spinning: true, sections: [{length: 0.8 m, outer_diameter: 40 mm, material: steel, elements: 16}]}
  springs:
    - {name: b1, node: 3, k: 2e6 N/m}
    - {name: b2, node: 15, k: 2e6 N/m}
analyses:
  modal: {speed: 10000 rpm, max_frequency: 1500 Hz}
)";

const char* kImportedStudy = R"(study: {name: imported}
model:
  bodies:
    - name: shaft
      spinning: true
      import: {M: m.mtx, K: k.mtx, G: g.mtx, dof_map: dofs.csv}
  springs:
    - {name: b1, node: 3, k: 2e6 N/m}
    - {name: b2, node: 15, k: 2e6 N/m}
analyses:
  modal: {speed: 10000 rpm, max_frequency: 1500 Hz}
)";

std::vector<double> Frequencies(const Study& st) {
  RotorModel model(st.model);
  ModalOptions o;
  o.max_frequency_hz = st.modal.max_frequency_hz;
  ModalSolver solver(model, o);
  std::vector<double> f;
  for (const auto& m : solver.Solve(st.modal.speeds[0]).modes) f.push_back(m.freq_hz);
  return f;
}

TEST(Import, MatrixMarketRoundTripReproducesNativeModel) {
  testing::TempDir dir;
  Study native = ParseStudy(LoadConfigString(kNativeStudy, "native.yaml"), "native.yaml");
  RotorModelSpec beam_only = native.model;
  beam_only.springs.clear();
  RotorModel beam(beam_only);
  WriteMatrixMarket(dir.File("m.mtx"), beam.M());
  WriteMatrixMarket(dir.File("k.mtx"), beam.K());
  WriteMatrixMarket(dir.File("g.mtx"), beam.G());
  {
    std::ofstream map(dir.File("dofs.csv"));
    map << "node,dof\n";
    const char* names[] = {"x", "y", "a", "b"};
    for (int n = 0; n < beam.nodes(); ++n)
      for (int d = 0; d < 4; ++d) map << n + 1 << "," << names[d] << "\n";
  }
  const std::string path = dir.Write("imported.yaml", kImportedStudy);
  Study imported = LoadStudy(path);
  ASSERT_TRUE(imported.model.bodies[0].imported.has_value());
  EXPECT_EQ(imported.model.bodies[0].imported->nodes, 17);
  std::vector<double> fn = Frequencies(native), fi = Frequencies(imported);
  ASSERT_EQ(fn.size(), fi.size());
  ASSERT_GT(fn.size(), 6u);
  for (size_t i = 0; i < fn.size(); ++i) EXPECT_NEAR(fi[i] / fn[i], 1.0, 1e-10) << i;
}

TEST(Import, PlanarModelFixesUnmappedDofs) {
  // A model given only in the y-z plane (y, a per node): the x and b DOFs are
  // fixed, so only the y-plane modes remain, each once.
  testing::TempDir dir;
  Study native = ParseStudy(LoadConfigString(kNativeStudy, "native.yaml"), "native.yaml");
  native.model.springs.clear();
  RotorModel beam(native.model);
  std::vector<int> keep;
  for (int n = 0; n < beam.nodes(); ++n) {
    keep.push_back(4 * n + kDofY);
    keep.push_back(4 * n + kDofA);
  }
  auto sub = [&](const SparseMatrixD& a) {
    Eigen::MatrixXd d = Eigen::MatrixXd(a), s(keep.size(), keep.size());
    for (size_t i = 0; i < keep.size(); ++i)
      for (size_t j = 0; j < keep.size(); ++j) s(i, j) = d(keep[i], keep[j]);
    return SparseMatrixD(s.sparseView());
  };
  WriteMatrixMarket(dir.File("m.mtx"), sub(beam.M()));
  WriteMatrixMarket(dir.File("k.mtx"), sub(beam.K()));
  {
    std::ofstream map(dir.File("dofs.csv"));
    map << "node,dof\n";
    for (int n = 0; n < beam.nodes(); ++n) map << n + 1 << ",y\n" << n + 1 << ",a\n";
  }
  dir.Write("planar.yaml", R"(study: {name: planar}
model:
  bodies:
    - {name: beam, import: {M: m.mtx, K: k.mtx, dof_map: dofs.csv}}
analyses:
  modal: {speed: 0, max_frequency: 1500 Hz}
)");
  Study planar = LoadStudy(dir.File("planar.yaml"));
  RotorModel pm(planar.model);
  EXPECT_EQ(pm.free_dofs().size(), keep.size());
  std::vector<double> fp = Frequencies(planar);
  native.modal.speeds = {0.0};
  std::vector<double> fn = Frequencies(native);
  // Native: every frequency twice (x and y planes); planar: once.
  ASSERT_EQ(2 * fp.size(), fn.size());
  for (size_t i = 0; i < fp.size(); ++i) {
    if (fn[2 * i] < 1.0) continue;  // rigid-body modes at ~0 Hz
    EXPECT_NEAR(fp[i] / fn[2 * i], 1.0, 1e-9) << i;
  }
}

TEST(Import, BadMatrixMarketFileIsAnInputError) {
  testing::TempDir dir;
  dir.Write("m.mtx", "%%MatrixMarket matrix coordinate real general\n2 2 1\n3 1 1.0\n");
  dir.Write("k.mtx", "%%MatrixMarket matrix coordinate real general\n2 2 1\n1 1 1.0\n");
  dir.Write("dofs.csv", "node,dof\n1,x\n1,y\n");
  const std::string path = dir.Write("s.yaml", R"(study: {name: bad}
model:
  bodies:
    - {name: beam, import: {M: m.mtx, K: k.mtx, dof_map: dofs.csv}}
analyses:
  modal: {speed: 0}
)");
  try {
    LoadStudy(path);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("s.yaml:4:"), std::string::npos) << msg;
    EXPECT_NE(msg.find("m.mtx:3: index out of range"), std::string::npos) << msg;
  }
}

}  // namespace
}  // namespace ambsynth
