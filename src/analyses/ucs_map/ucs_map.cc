// The undamped critical speed map as an analysis module (study/analysis_module.h):
//
//   analyses:
//     ucs_map: {springs: [names], stiffness: GRID, critical_speeds: 4}
//
// The named springs (bearing springs of the model, or a magnetic bearing's
// equivalent spring) are set to an isotropic stiffness k for each value of the
// grid; the lowest `critical_speeds` synchronous critical speeds of the
// undamped model are found at each (analysis/campbell.h UcsMap). Output:
// ucs_map.csv (stiffness_N_per_m, order, speed_rpm, whirl), a warning per grid
// value without critical speeds (a statically unstable suspension), and the
// report section "Undamped critical speed map".
#include "ambsynth/analyses/ucs_map.h"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>

#include "ambsynth/core/errors.h"
#include "ambsynth/report/tables.h"
#include "ambsynth/study/analysis_module.h"
#include "ambsynth/study/config_reader.h"
#include "ambsynth/study/study_config.h"
#include "analyses/registry.h"

namespace ambsynth {

namespace embedded {
extern const char* const kModuleJs_ucs_map_chunks[];
extern const std::size_t kModuleJs_ucs_map_count;
}  // namespace embedded

namespace {

class UcsMapModule final : public AnalysisModule {
 public:
  std::string_view name() const override { return "ucs_map"; }
  AnalysisStage stage() const override { return AnalysisStage::kStructure; }

  std::unique_ptr<AnalysisOptions> Parse(const ConfigNode& block,
                                         const Study& study) const override {
    auto out = std::make_unique<UcsMapOptions>();
    UcsOptions& o = out->ucs;
    MapReader u(block, "analyses.ucs_map");
    const ConfigNode& springs = RequireSeq(u.RequiredNode("springs"), "springs");
    std::vector<std::string> names;
    for (const auto& s : study.model.springs) names.push_back(s.name);
    for (const auto& item : springs.items()) {
      const std::string s = ScalarString(item, "springs");
      if (std::find(names.begin(), names.end(), s) == names.end()) {
        std::string hint = ClosestMatch(s, names);
        throw InputError(item.mark(),
                         fmt::format("analyses.ucs_map: no spring of that name{}",
                                     hint.empty() ? "" : fmt::format("; did you mean '{}'?", hint)),
                         "springs", s);
      }
      o.springs.push_back(s);
    }
    if (o.springs.empty())
      throw InputError(springs.mark(), "analyses.ucs_map: list at least one spring", "springs");
    o.stiffness =
        ParseGrid(u.RequiredNode("stiffness"), "stiffness", dim::Stiffness(), "analyses.ucs_map");
    if (o.stiffness.front() <= 0) u.Fail("stiffness", "stiffness values must be positive");
    o.critical_speeds = u.Int("critical_speeds", 4);
    if (o.critical_speeds < 1) u.Fail("critical_speeds", "must be at least 1");
    u.Finish();
    return out;
  }

  std::unique_ptr<AnalysisOutput> Run(const AnalysisOptions& options,
                                      const AnalysisRunContext& context) const override {
    const auto& o = static_cast<const UcsMapOptions&>(options);
    auto out = std::make_unique<UcsMapOutput>();
    out->ucs = UcsMap(context.model, o.ucs);
    for (const auto& [k, why] : out->ucs.skipped)
      context.warnings->push_back(
          fmt::format("ucs_map: no critical speeds at k = {:.4g} N/m: {}", k, why));
    return out;
  }

  void Write(const AnalysisOutput& output, const std::string& dir,
             nlohmann::json* /*summary*/) const override {
    const auto& r = static_cast<const UcsMapOutput&>(output);
    WriteUcsCsv((std::filesystem::path(dir) / "ucs_map.csv").string(), r.ucs.points);
  }

  std::vector<ReportSection> Report(const ReportContext& context,
                                    nlohmann::json* data) const override {
    if (!context.Has("ucs_map.csv")) return {};
    (*data)["ucs"] = context.Columns("ucs_map.csv", {"stiffness_N_per_m", "order", "speed_rpm"});
    return {{"sec-ucs", "Undamped critical speed map",
             "<p class=\"note\">Synchronous critical speeds with the named bearing springs set to "
             "an isotropic stiffness.</p>\n" +
                 context.Plot("plot-ucs")}};
  }

  std::string ReportScript() const override {
    return JoinChunks(embedded::kModuleJs_ucs_map_chunks, embedded::kModuleJs_ucs_map_count);
  }
};

}  // namespace

const AnalysisModule& UcsMapAnalysis() {
  static const UcsMapModule module;
  return module;
}

}  // namespace ambsynth
