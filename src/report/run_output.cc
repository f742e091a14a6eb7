#include "ambsynth/report/run_output.h"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <thread>

#include "ambsynth/core/errors.h"
#include "ambsynth/core/files.h"
#include "ambsynth/core/provenance.h"
#include "ambsynth/core/units.h"
#include "ambsynth/report/actuator_report.h"
#include "ambsynth/report/html_report.h"
#include "ambsynth/report/tables.h"
#include "ambsynth/study/metrics.h"

namespace ambsynth {

namespace fs = std::filesystem;

std::string HashText(const std::string& text) {
  uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return fmt::format("{:016x}", h);
}

nlohmann::json SummaryHeader(const std::string& study, const std::string& run_id,
                             const std::string& study_file, const std::string& started) {
  nlohmann::json j;
  j["study"] = study;
  j["run_id"] = run_id;
  j["study_file"] = study_file;
  const Provenance prov = CurrentProvenance();
  j["ambsynth_version"] = prov.version;
  j["ambsynth_revision"] = prov.revision;
  j["machine"] = {{"hostname", prov.hostname}, {"cores", prov.cores}};
  j["started"] = started;
  j["finished"] = UtcNowIso();
  return j;
}

std::string MakeRunId(const std::string& config_hash) {
  std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof(buf), "%Y%m%dT%H%M%SZ", &tm);
  return fmt::format("{}-{}", buf, config_hash.substr(0, 8));
}

namespace {

// summary.json is read by people: its numbers are written to 15 significant
// digits, which drops the rounding noise of unit conversions in the last two
// (14999.999999999998 rpm, 28.800000000000004 W) and keeps every digit a
// double carries of its own. metrics.json keeps all 17 (the values a sweep
// stores, compared bit for bit).
void ShortenNumbers(nlohmann::json* j) {
  if (j->is_number_float()) {
    const double v = j->get<double>();
    if (std::isfinite(v)) *j = std::stod(fmt::format("{:.15g}", v));
  } else if (j->is_object() || j->is_array()) {
    for (auto& x : *j) ShortenNumbers(&x);
  }
}

}  // namespace

namespace {

// The controller chains per bearing axis (study.controllers[j] is bearing j/2,
// axis x for even j), in the units of the report.
nlohmann::json ControllersJson(const Study& study) {
  constexpr double kTwoPi = 6.283185307179586;
  nlohmann::json out = nlohmann::json::array();
  for (size_t j = 0; j < study.controllers.size(); ++j) {
    const ControllerSpec& c = study.controllers[j];
    nlohmann::json jc;
    jc["bearing"] = j / 2 < study.bearings.size() ? study.bearings[j / 2].name : std::string();
    jc["axis"] = j % 2 == 0 ? "x" : "y";
    jc["kp"] = c.kp;
    jc["tau_p_s"] = c.tau_p;
    jc["kd_s"] = c.kd;
    jc["tau_d_s"] = c.tau_d;
    jc["kint"] = c.kint;
    jc["tau_int_s"] = c.tau_int;
    nlohmann::json leads = nlohmann::json::array();
    for (const auto& l : c.leads) {
      // Given by centre and gain (z0 = -centre/sqrt(gain), p0 = -centre*sqrt(gain),
      // Kld = gain; control/blocks.h) or by zero, pole and gain.
      const bool by_centre = l.centre > 0;
      const double z0 = by_centre ? -l.centre / std::sqrt(l.gain) : l.z0;
      const double p0 = by_centre ? -l.centre * std::sqrt(l.gain) : l.p0;
      nlohmann::json jl = {{"zero_hz", -z0 / kTwoPi},
                           {"pole_hz", -p0 / kTwoPi},
                           {"gain", by_centre ? l.gain : l.kld}};
      if (by_centre) {
        jl["centre_hz"] = l.centre / kTwoPi;
        jl["gain_as"] = l.gain_as == LeadGainAs::kDecibel ? "dB" : "ratio";  // gain: the ratio
      }
      leads.push_back(jl);
    }
    jc["leads"] = leads;
    nlohmann::json notches = nlohmann::json::array();
    for (const auto& n : c.notches) {
      nlohmann::json jn = {{"name", n.name},
                           {"tracking", n.tracking},
                           {"q", n.q},
                           {"on_from_rpm", RadPerSecToRpm(n.on_from)},
                           {"on_to_rpm", n.on_to > 0 ? RadPerSecToRpm(n.on_to) : 0.0}};
      if (n.tracking)
        jn["harmonic"] = n.harmonic;
      else
        jn["centre_hz"] = n.centre / kTwoPi;
      notches.push_back(jn);
    }
    jc["notches"] = notches;
    jc["lowpass_hz"] = c.lowpass / kTwoPi;
    jc["lowpass_order"] = c.lowpass_order;
    jc["delay_s"] = c.delay;
    jc["delay_order"] = c.delay_order;
    if (c.digital.enabled())
      jc["digital"] = {{"sample_rate_hz", c.digital.sample_rate_hz},
                       {"computation_delay_s", c.digital.computation_delay},
                       {"prewarp", c.digital.prewarp},
                       {"anti_alias_hz", c.digital.anti_alias_hz},
                       {"anti_alias_order", c.digital.anti_alias_order}};
    out.push_back(jc);
  }
  return out;
}

// Every exclusion of the study with the modes it took out and those it
// refused (frequency, damping, |L| there), over all closed-loop speeds.
nlohmann::json ExclusionsJson(const RunResults& res) {
  nlohmann::json out = nlohmann::json::array();
  for (size_t e = 0; e < res.closed_loop_exclusions.size(); ++e) {
    const ModeExclusion& ex = res.closed_loop_exclusions[e];
    nlohmann::json excluded = nlohmann::json::array(), refused = nlohmann::json::array();
    for (const auto& pt : res.closed_campbell.points)
      for (const Mode& md : pt.modes) {
        if (md.exclusion != static_cast<int>(e)) continue;
        nlohmann::json jm = {
            {"speed_rpm", RadPerSecToRpm(pt.speed)},
            {"freq_hz", md.freq_hz},
            {"damping_ratio", md.damping_ratio},
            {"label", md.label},
            {"unstable", md.unstable},
            {"loop_gain_peak_db", std::isfinite(md.loop_gain_peak)
                                      ? nlohmann::json(20.0 * std::log10(md.loop_gain_peak))
                                      : nlohmann::json(nullptr)}};
        (md.excluded ? excluded : refused).push_back(jm);
      }
    nlohmann::json je = {{"reason", ex.reason},
                         {"above_hz", ex.above_hz},
                         {"max_loop_gain_db", 20.0 * std::log10(ex.max_loop_gain)},
                         {"excluded", excluded},
                         {"refused", refused}};
    if (ex.below_hz > 0) je["below_hz"] = ex.below_hz;
    if (!ex.label.empty()) je["label"] = ex.label;
    out.push_back(je);
  }
  return out;
}

std::vector<std::string> AxisNames(const Study& study) {
  std::vector<std::string> names;
  for (const auto& b : study.bearings)
    for (const char* a : {"x", "y"}) names.push_back(b.name + "." + a);
  return names;
}

}  // namespace

namespace {

[[noreturn]] void RefuseOut(const std::string& dir, const std::string& why) {
  throw InputError(SourceMark{"<command line>", 0, 0}, fmt::format("--out {}: {}", dir, why),
                   "--out", dir);
}

// The marker of `dir` (kind and listed files); nullopt when absent or unreadable.
struct Marker {
  std::string kind;
  std::set<std::string> files;
};
std::optional<Marker> ReadMarker(const fs::path& dir) {
  std::ifstream in(dir / kRunMarker);
  if (!in) return std::nullopt;
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    Marker m;
    m.kind = j.at("kind").get<std::string>();
    if (j.contains("files"))
      for (const auto& f : j.at("files")) m.files.insert(f.get<std::string>());
    return m;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

// Regular files under `dir`, relative, sorted.
std::vector<std::string> ListFiles(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (!e.is_directory()) out.push_back(fs::relative(e.path(), dir).generic_string());
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

void CheckReplaceable(const std::string& dir, const std::string& kind) {
  const fs::path target(dir);
  std::error_code ec;
  if (ContainsCurrentDirectory(dir))
    RefuseOut(dir,
              "is the current directory or one of its parents; name a new directory for the "
              "results");
  const fs::file_status st = fs::symlink_status(target, ec);
  if (!fs::exists(st)) return;
  if (fs::is_symlink(st))
    RefuseOut(dir, "is a symbolic link; give the directory itself or a new name");
  if (!fs::is_directory(st))
    RefuseOut(dir,
              "is a file (--out names a directory); nothing was written and the file was "
              "not touched");
  if (fs::is_empty(target, ec)) return;
  const auto marker = ReadMarker(target);
  if (!marker)
    RefuseOut(dir, fmt::format("exists and is not empty, and was not written by ambsynth (no {}); "
                               "nothing of it is deleted: choose a new directory",
                               kRunMarker));
  if (marker->kind != kind)
    RefuseOut(dir, fmt::format("holds an ambsynth {} result, not a {}; choose a new directory",
                               marker->kind, kind));
  // Only what the tool wrote there may go: a file the user added keeps the
  // whole directory (the stale temporaries of dead ambsynth processes go).
  RemoveStaleTemporaries(dir, "", "tmp");
  std::vector<std::string> foreign;
  for (const auto& f : ListFiles(target))
    if (f != kRunMarker && !marker->files.count(f)) foreign.push_back(f);
  if (!foreign.empty())
    RefuseOut(dir, fmt::format("holds {} file(s) ambsynth did not write there ({}{}); they are not "
                               "deleted: move them or choose a new directory",
                               foreign.size(), foreign.front(), foreign.size() > 1 ? ", ..." : ""));
}

void WriteStaged(const std::string& dir, const std::string& kind,
                 const std::function<void(const std::string& stage)>& write) {
  const fs::path target = fs::path(dir);
  CheckReplaceable(dir, kind);
  const fs::path parent = target.has_parent_path() ? target.parent_path() : fs::path(".");
  fs::create_directories(parent);
  const std::string name = target.filename().string();
  RemoveStaleTemporaries(parent.string(), name, "partial");
  RemoveStaleTemporaries(parent.string(), name, "old");
  const fs::path stage = TemporaryName(target.string(), "partial");
  fs::remove_all(stage);
  fs::create_directories(stage);
  try {
    write(stage.string());
    nlohmann::json m;
    m["kind"] = kind;
    m["files"] = ListFiles(stage);
    m["written_by"] = "ambsynth " + CurrentProvenance().version;
    std::ofstream(stage / kRunMarker) << m.dump(1) << '\n';
    CheckReplaceable(dir, kind);  // again: the user may have added a file meanwhile
    std::error_code ec;
    if (fs::exists(fs::symlink_status(target, ec)) && !fs::is_empty(target, ec)) {
      // Ours (checked): moved aside, the new one renamed in, then deleted.
      const fs::path old = TemporaryName(target.string(), "old");
      fs::rename(target, old);
      try {
        fs::rename(stage, target);
      } catch (...) {
        fs::rename(old, target, ec);
        throw;
      }
      fs::remove_all(old, ec);
    } else {
      fs::rename(stage, target);  // replaces an empty directory
    }
  } catch (...) {
    std::error_code ec;
    fs::remove_all(stage, ec);
    throw;
  }
}

std::vector<VerdictLine> VerdictLines(const Study& study, const RunResults& res) {
  std::vector<VerdictLine> out;
  if (study.closed_loop.enabled && !res.stability.empty()) {
    const StabilityOverSpeed v = SummariseStability(res.closed_loop_speeds, res.stability);
    const double lo = RadPerSecToRpm(res.closed_loop_speeds.front());
    const double hi = RadPerSecToRpm(res.closed_loop_speeds.back());
    std::string excl;
    if (v.excluded_max > 0)
      excl = fmt::format(", {} gain-stabilised mode(s) excluded (summary.json)", v.excluded_max);
    if (v.stable)
      out.push_back(
          {true, fmt::format("closed loop: STABLE at every speed {:.0f}-{:.0f} rpm ({} "
                             "speeds, every retained mode{}); least damped {:.1f} Hz "
                             "({}), damping ratio {:.3g} % at {:.0f} rpm",
                             lo, hi, v.speeds, excl, v.worst_freq_hz, v.worst_label,
                             100.0 * v.worst_damping_ratio, RadPerSecToRpm(v.worst_speed))});
    else
      out.push_back(
          {false,
           fmt::format("closed loop: UNSTABLE at {} of {} speeds ({:.0f}-{:.0f} rpm), up to "
                       "{} unstable mode(s) at one speed; worst {:.1f} Hz ({}), damping "
                       "ratio {:.3g} % at {:.0f} rpm{}{}",
                       v.unstable_speeds, v.speeds, RadPerSecToRpm(v.first_unstable_speed),
                       RadPerSecToRpm(v.last_unstable_speed), v.unstable_modes_max, v.worst_freq_hz,
                       v.worst_label, 100.0 * v.worst_damping_ratio, RadPerSecToRpm(v.worst_speed),
                       v.unconverged_speeds > 0 ? "; verdict not converged in the modes" : "",
                       excl)});
  }
  if (study.sensitivity.enabled) {
    const SensitivitySummary ss = SummariseSensitivity(res.sensitivity_speed, res.sensitivity_peaks,
                                                       res.sensitivity_speed_peaks);
    if (ss.valid)
      out.push_back({ss.zone_worst <= "B",
                     fmt::format("sensitivity (ISO 14839-3): peak {:.2f} ({:.1f} dB), zone {} at "
                                 "{:.0f} rpm",
                                 ss.peak_max, 20.0 * std::log10(ss.peak_max), ss.zone_worst,
                                 RadPerSecToRpm(ss.at_speed))});
    else
      out.push_back({false, "sensitivity (ISO 14839-3): not applicable: the loop is unstable at " +
                                fmt::format("{:.0f} rpm", RadPerSecToRpm(ss.invalid_speeds[0]))});
  }
  if (study.harmonic_response.enabled && !res.harmonic.voltage.empty()) {
    const HarmonicSummary h =
        SummariseHarmonic(res.harmonic, study.harmonic_response.options.speeds);
    double limit = 0.0;
    for (const auto& v : res.harmonic.voltage) limit = std::max(limit, v.limit);
    if (h.invalid_speeds == h.speeds) {
      out.push_back({false,
                     "coil voltage, current and orbit: no steady state at any speed (the "
                     "loop is unstable): not reported"});
      return out;
    }
    const std::string partial = h.complete()
                                    ? std::string()
                                    : fmt::format(
                                          " (over the {} of {} speeds where the loop is stable; no "
                                          "steady state at the others)",
                                          h.speeds - h.invalid_speeds, h.speeds);
    if (limit > 0)
      out.push_back(
          {h.complete() && h.voltage_margin_min >= 0,
           fmt::format("coil voltage: peak {:.1f} V against the {:.0f} V amplifier "
                       "(margin {:.0f} %) at {:.0f} rpm, {}{}",
                       h.voltage_peak_max, limit, 100.0 * h.voltage_margin_min,
                       RadPerSecToRpm(h.voltage_margin_speed), h.voltage_margin_at, partial)});
    else
      out.push_back({h.complete(), fmt::format("coil voltage: peak {:.1f} V (no amplifier limit "
                                               "given){}",
                                               h.voltage_peak_max, partial)});
    if (std::isfinite(h.current_margin_min))
      out.push_back({h.complete() && h.current_margin_min >= 0,
                     fmt::format("coil current: peak {:.2f} A (bias + control), margin {:.0f} % "
                                 "to the rating",
                                 h.current_peak_max, 100.0 * h.current_margin_min)});
    out.push_back({h.complete() && h.displacement_zone_worst <= "B",
                   fmt::format("orbit: {:.0f} % of the catcher clearance at most, zone {} "
                               "(ISO 14839-2)",
                               100.0 * h.displacement_ratio_max, h.displacement_zone_worst)});
    // API 617: the imbalance response's peaks against the operating range.
    const auto& o = study.harmonic_response.options;
    if (h.complete() && !res.harmonic.unbalance.empty()) {
      double af = 0.0;
      int failing = 0, coarse = 0, shoulders = 0;
      for (const auto& p : res.api617) {
        if (std::isfinite(p.amplification_factor)) af = std::max(af, p.amplification_factor);
        if (!p.meets) ++failing;
        if (!std::isfinite(p.amplification_factor))
          ++shoulders;
        else if (!p.resolved)
          ++coarse;
      }
      std::vector<std::string> flags;
      if (coarse > 0)
        flags.push_back(
            fmt::format("{} under-resolved by the speed grid: AF a lower bound", coarse));
      if (shoulders > 0)
        flags.push_back(fmt::format(
            "{} without a half-power point on one side: no AF, judged against the largest "
            "margin",
            shoulders));
      const std::string unresolved =
          flags.empty() ? std::string() : fmt::format(" ({})", fmt::join(flags, "; "));
      if (res.api617.empty())
        out.push_back({true, "API 617: no peak of the imbalance response on the speed grid"});
      else if (o.max_operating_speed > 0)
        out.push_back(
            {failing == 0, fmt::format("API 617: {} peak(s) of the imbalance response{}, AF {:.2f} "
                                       "at most; {} against the {}",
                                       res.api617.size(), unresolved, af,
                                       failing == 0 ? std::string("every separation margin met")
                                                    : fmt::format("{} fail", failing),
                                       o.min_operating_speed == o.max_operating_speed
                                           ? fmt::format("{:.0f} rpm operating speed",
                                                         RadPerSecToRpm(o.max_operating_speed))
                                           : fmt::format("{:.0f}-{:.0f} rpm operating range",
                                                         RadPerSecToRpm(o.min_operating_speed),
                                                         RadPerSecToRpm(o.max_operating_speed)))});
      else
        out.push_back({true, fmt::format("API 617: {} peak(s) of the imbalance response{}, AF "
                                         "{:.2f} at most (no operating_range: no separation "
                                         "margins)",
                                         res.api617.size(), unresolved, af)});
    }
  }
  if (!res.static_loads.empty()) {
    const BearingStaticLoad* worst = &res.static_loads.front();
    for (const auto& s : res.static_loads)
      if (s.ratio > worst->ratio) worst = &s;
    out.push_back({worst->ratio <= 1.0,
                   fmt::format("static load: {:.0f} % of the available control current at most "
                               "({}: {:.4g} N needs {:.3g} A of {:.3g} A, limit: {})",
                               100.0 * worst->ratio, worst->bearing, worst->force,
                               worst->required_current, worst->available_current, worst->limit)});
  }
  return out;
}

void WriteRunDirectory(const std::string& dir, const Study& study, const RunResults& res,
                       const RunOutputInfo& info) {
  WriteStaged(dir, "run", [&](const std::string& stage_dir) {
    const fs::path stage(stage_dir);
    const RotorModel& model = *res.model;
    if (!res.modal.empty()) {
      WriteModesCsv((stage / "modes.csv").string(), res.modal);
      if (study.modal.shapes)
        WriteModeShapesCsv((stage / "mode_shapes.csv").string(), res.modal, model);
    }
    if (!res.campbell.points.empty())
      WriteCampbellCsv((stage / "campbell.csv").string(), res.campbell, "open");
    if (study.critical_speeds.enabled)
      WriteCriticalSpeedsCsv((stage / "critical_speeds.csv").string(), res.critical_speeds);
    // The analysis modules' tables, and their summary keys (merged below).
    nlohmann::json module_summary = nlohmann::json::object();
    for (const ModuleResult& r : res.modules)
      r.module->Write(*r.output, stage.string(), &module_summary);
    if (study.harmonic_response.enabled) {
      WriteHarmonicResponseCsvs(stage.string(), res.harmonic);
      if (!res.harmonic.unbalance.empty())
        WriteApi617Csv((stage / "api617.csv").string(), res.api617);
    }
    if (study.closed_loop.enabled) {
      std::vector<std::pair<const CampbellResult*, std::string>> parts;
      if (study.campbell.enabled) parts.emplace_back(&res.campbell, "open");
      parts.emplace_back(&res.closed_campbell, "closed");
      WriteCampbellCsv((stage / "campbell.csv").string(), parts);
      WriteStabilityCsv((stage / "stability.csv").string(), res.closed_loop_speeds, res.stability);
      WriteClosedLoopModesCsv((stage / "closed_loop_modes.csv").string(), res.closed_campbell,
                              AxisNames(study));
    }
    if (study.sensitivity.enabled) {
      WriteAxisResponseCsv((stage / "sensitivity.csv").string(), res.sensitivity);
      WriteSensitivityPeaksCsv((stage / "sensitivity_peaks.csv").string(), res.sensitivity_peaks);
      if (!res.sensitivity_speed_peaks.empty())
        WriteSensitivitySpeedsCsv((stage / "sensitivity_speeds.csv").string(),
                                  res.sensitivity_speed_peaks);
      WriteAxisResponseCsv((stage / "bode_controller.csv").string(), res.controller_bode);
      WriteAxisResponseCsv((stage / "loop_gain.csv").string(), res.loop_gain);
      WriteMarginsCsv((stage / "margins.csv").string(), res.margins, res.sensitivity_valid);
      WriteAxisResponseCsv((stage / "compliance.csv").string(), res.compliance);
    }

    nlohmann::json j = SummaryHeader(
        study.name, info.run_id, info.study_file,
        !info.started.empty()
            ? info.started
            : UtcIso(std::time(nullptr) - static_cast<std::time_t>(std::ceil(res.seconds))));
    j.update(module_summary);
    j["description"] = study.description;
    j["config_hash"] = info.config_hash;
    j["overrides"] = info.overrides;
    if (!study.controllers.empty()) j["controllers"] = ControllersJson(study);
    nlohmann::json bodies = nlohmann::json::array();
    for (size_t b = 0; b < model.spec().bodies.size(); ++b) {
      const BodySpec& body = model.spec().bodies[b];
      int first = 0;
      for (size_t k = 0; k < b; ++k) first += model.spec().bodies[k].NodeCount();
      bodies.push_back({{"name", body.name},
                        {"spinning", body.spinning},
                        {"first_node", first + 1},
                        {"last_node", first + body.NodeCount()},
                        {"mass_kg", model.BodyMass(static_cast<int>(b))}});
    }
    j["model"] = {{"name", model.spec().name}, {"nodes", model.nodes()},
                  {"dof", model.dof()},        {"free_dof", model.free_dofs().size()},
                  {"states", 2 * model.dof()}, {"bodies", bodies}};
    // Magnetic bearings: the derived actuator properties (same keys as
    // `ambsynth actuator`) under their names.
    nlohmann::json bearings = nlohmann::json::object();
    for (const auto& b : study.bearings) {
      nlohmann::json jb = ActuatorReport(b.actuator, &b, 0.0);
      jb["rotor_node"] = b.rotor_node + 1;
      jb["stator_node"] =
          b.stator_node >= 0 ? nlohmann::json(b.stator_node + 1) : nlohmann::json("ground");
      for (const auto& s : res.static_loads) {
        if (s.bearing != b.name) continue;
        nlohmann::json axes = nlohmann::json::array();
        for (const auto& a : s.axes)
          axes.push_back({{"force_N", a.force}, {"control_current_A", a.required_current}});
        jb["static_load"] = {{"source", s.declared ? "declared static_load" : "model.gravity"},
                             {"force_N", s.force},
                             {"axes", axes},
                             {"control_current_A", s.required_current},
                             {"available_current_A", s.available_current},
                             {"binding_limit", s.limit},
                             {"current_ratio", s.ratio},
                             {"capacity_N", s.capacity}};
      }
      bearings[b.name] = jb;
    }
    if (!study.bearings.empty()) j["bearings"] = bearings;
    if (study.closed_loop.enabled) {
      const StabilityOverSpeed v = SummariseStability(res.closed_loop_speeds, res.stability);
      j["stability"] = {
          {"stable", v.stable},
          {"verdict", "every retained mode at every speed, except justified exclusions"},
          {"unstable_speeds", v.unstable_speeds},
          {"unstable_speeds_rpm",
           v.unstable_speeds > 0 ? nlohmann::json::array({RadPerSecToRpm(v.first_unstable_speed),
                                                          RadPerSecToRpm(v.last_unstable_speed)})
                                 : nlohmann::json(nullptr)},
          {"unstable_modes_max", v.unstable_modes_max},
          {"lowest_unstable_hz", v.lowest_unstable_hz > 0 ? nlohmann::json(v.lowest_unstable_hz)
                                                          : nlohmann::json(nullptr)},
          {"worst_mode",
           {{"speed_rpm", RadPerSecToRpm(v.worst_speed)},
            {"freq_hz", v.worst_freq_hz},
            {"damping_ratio", v.worst_damping_ratio},
            {"real_per_s", v.worst_real},
            {"label", v.worst_label}}},
          {"min_damping_ratio", v.min_damping_ratio},
          {"spectral_abscissa_max_per_s", v.spectral_abscissa_max},
          {"max_stable_freq_hz", v.max_stable_freq_hz},
          {"band_hz", res.closed_loop_band_hz},
          {"verdict_converged", v.unconverged_speeds == 0},
          {"excluded_max", v.excluded_max},
          {"refused_max", v.refused_max},
          {"exclusions", ExclusionsJson(res)}};
      j["closed_loop"] = {{"states", res.closed_loop_states},
                          {"reduced_states", res.closed_loop_reduced_states},
                          {"retained_modes", res.closed_loop_modes},
                          {"check_modes", res.closed_loop_check_modes},
                          {"check", "finer level: every retained eigenvalue matched"},
                          {"max_convergence_change", res.closed_loop_convergence},
                          {"max_backward_error", res.closed_loop_backward_error}};
      j["model"]["states"] = res.closed_loop_states;
    }
    if (study.sensitivity.enabled) {
      const SensitivitySummary ss = SummariseSensitivity(
          res.sensitivity_speed, res.sensitivity_peaks, res.sensitivity_speed_peaks);
      nlohmann::json speeds = nlohmann::json::array(), invalid = nlohmann::json::array();
      for (const auto& sp : res.sensitivity_speed_peaks) speeds.push_back(RadPerSecToRpm(sp.first));
      for (double w : ss.invalid_speeds) invalid.push_back(RadPerSecToRpm(w));
      j["sensitivity"] = {
          {"valid", ss.valid},
          {"peak_max", ss.valid ? nlohmann::json(ss.peak_max) : nlohmann::json(nullptr)},
          {"zone_worst", ss.valid ? ss.zone_worst : std::string("n/a")},
          {"speed_rpm", RadPerSecToRpm(res.sensitivity_speed)},
          {"peak_speeds_rpm", speeds},
          {"peak_max_at_rpm", RadPerSecToRpm(ss.at_speed)},
          {"not_applicable_at_rpm", invalid},
          {"refined", "adaptive (grid maxima and lightly damped modes, golden section)"}};
      if (!ss.valid)
        j["sensitivity"]["note"] = "not applicable: the loop is unstable at the listed speeds";
      nlohmann::json margins = nlohmann::json::array();
      for (const auto& m : res.margins) {
        const auto num = [](double v) {
          return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
        };
        margins.push_back({{"bearing", m.bearing},
                           {"axis", m.axis},
                           {"phase_margin_min_deg", num(m.min_phase_margin_deg)},
                           {"gain_margin_min_db", num(m.min_gain_margin_db)},
                           {"gain_crossings", m.gain_crossings.size()},
                           {"disk_margin", num(m.disk_margin)},
                           {"disk_gain_margin_db", num(m.disk_gain_margin_db)},
                           {"disk_phase_margin_deg", num(m.disk_phase_margin_deg)}});
      }
      j["margins"] = {{"valid", res.sensitivity_valid},
                      {"speed_rpm", RadPerSecToRpm(res.sensitivity_speed)},
                      {"axes", margins}};
    }
    if (study.harmonic_response.enabled) {
      const HarmonicSummary h =
          SummariseHarmonic(res.harmonic, study.harmonic_response.options.speeds);
      const auto num = [](double v) {
        return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
      };
      j["voltage"] = {{"peak_max_V", h.voltage_peak_max},
                      {"margin_min", num(h.voltage_margin_min)},
                      {"at_speed_rpm", RadPerSecToRpm(h.voltage_margin_speed)},
                      {"at", h.voltage_margin_at},
                      {"complete", h.complete()}};
      j["current"] = {{"peak_max_A", h.current_peak_max},
                      {"margin_min", num(h.current_margin_min)},
                      {"force_demand_ratio_max", h.force_demand_ratio_max}};
      j["displacement"] = {{"ratio_max", h.displacement_ratio_max},
                           {"zone_worst", h.displacement_zone_worst}};
      j["harmonic_response"] = {{"speeds", h.speeds},
                                {"invalid_speeds", h.invalid_speeds},
                                {"harmonics", res.harmonic.harmonics}};
      if (!h.complete())
        j["harmonic_response"]["note"] =
            "no steady state where the loop is unstable: those speeds are left out of the worst "
            "cases (valid = false in the tables)";
      if (!res.harmonic.unbalance.empty()) {
        // API 617 peaks of the imbalance response (api617.csv).
        nlohmann::json peaks = nlohmann::json::array();
        bool meets = true;
        for (const auto& p : res.api617) {
          meets = meets && p.meets;
          peaks.push_back({{"location", p.location},
                           {"critical_speed_rpm", RadPerSecToRpm(p.speed)},
                           {"amplification_factor", num(p.amplification_factor)},
                           {"separation_margin_required", num(p.separation_margin_required)},
                           {"separation_margin", num(p.separation_margin)},
                           {"meets", p.meets},
                           {"resolved", p.resolved}});
        }
        const auto& o = study.harmonic_response.options;
        nlohmann::json api = {{"evaluated", h.complete()}, {"peaks", peaks}};
        if (o.max_operating_speed > 0) {
          api["operating_range_rpm"] = {RadPerSecToRpm(o.min_operating_speed),
                                        RadPerSecToRpm(o.max_operating_speed)};
          api["meets"] = h.complete() && meets;
        }
        if (!h.complete())
          api["note"] = "not evaluated: the loop is unstable at some speeds of the grid";
        j["api617"] = api;
      }
    }
    j["analyses"] = res.analyses;
    j["numerics"] = {{"retained_modes", res.retained_modes},
                     {"check_modes", res.check_modes},
                     {"max_convergence_change", res.max_convergence_change},
                     {"max_unrefined_convergence_change", res.max_unrefined_convergence_change},
                     {"max_backward_error", res.max_backward_error},
                     // Every reported open-loop mode refined on the full model
                     // (analysis/modal.h "Refine or refuse"), not the option.
                     {"refined", study.numerics.refine && res.unrefined_modes == 0},
                     {"unrefined_modes", res.unrefined_modes},
                     {"refused_modes", res.refused_modes}};
    if (!res.critical_speeds.empty()) {
      nlohmann::json cs = nlohmann::json::array();
      for (const auto& c : res.critical_speeds)
        cs.push_back({{"harmonic", c.harmonic},
                      {"mode", c.mode},
                      {"speed_rpm", RadPerSecToRpm(c.speed)},
                      {"whirl", ToString(c.whirl)}});
      j["critical_speeds"] = cs;
    }
    j["warnings"] = res.warnings;
    j["elapsed_s"] = res.seconds;
    ShortenNumbers(&j);
    std::ofstream((stage / "summary.json").string()) << j.dump(2) << '\n';
    // The run's metrics under the names objectives, constraints and
    // comparisons use (study/metrics.h); null when not finite.
    nlohmann::json jm = nlohmann::json::object();
    for (const auto& [name, value] : Metrics(study, res))
      jm[name] = std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
    std::ofstream((stage / "metrics.json").string()) << jm.dump(2) << '\n';
    // Last, from the files above alone; a failure is a warning, the tables stay.
    WriteRunReport(stage_dir);
  });
}

}  // namespace ambsynth
