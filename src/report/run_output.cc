#include "ambsynth/report/run_output.h"

#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <thread>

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

std::string MakeRunId(const std::string& config_hash) {
  std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof(buf), "%Y%m%dT%H%M%SZ", &tm);
  return fmt::format("{}-{}", buf, config_hash.substr(0, 8));
}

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
      if (by_centre) jl["centre_hz"] = l.centre / kTwoPi;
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
    out.push_back(jc);
  }
  return out;
}

}  // namespace

void WriteStaged(const std::string& dir,
                 const std::function<void(const std::string& stage)>& write) {
  const fs::path target = fs::path(dir);
  const fs::path parent = target.has_parent_path() ? target.parent_path() : fs::path(".");
  fs::create_directories(parent);
  const fs::path stage = parent / fmt::format(".{}.partial-{}", target.filename().string(),
                                              static_cast<long>(getpid()));
  fs::remove_all(stage);
  fs::create_directories(stage);
  try {
    write(stage.string());
    if (fs::exists(target)) fs::remove_all(target);
    fs::rename(stage, target);
  } catch (...) {
    std::error_code ec;
    fs::remove_all(stage, ec);
    throw;
  }
}

void WriteRunDirectory(const std::string& dir, const Study& study, const RunResults& res,
                       const RunOutputInfo& info) {
  WriteStaged(dir, [&](const std::string& stage_dir) {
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
    if (study.ucs.enabled) WriteUcsCsv((stage / "ucs_map.csv").string(), res.ucs.points);
    if (study.harmonic_response.enabled) WriteHarmonicResponseCsvs(stage.string(), res.harmonic);
    if (study.frequency_response.enabled)
      WritePairResponseCsv((stage / "frequency_response.csv").string(), res.pair_responses);
    if (study.closed_loop.enabled) {
      std::vector<std::pair<const CampbellResult*, std::string>> parts;
      if (study.campbell.enabled) parts.emplace_back(&res.campbell, "open");
      parts.emplace_back(&res.closed_campbell, "closed");
      WriteCampbellCsv((stage / "campbell.csv").string(), parts);
      WriteStabilityCsv((stage / "stability.csv").string(), res.closed_loop_speeds, res.stability);
    }
    if (study.sensitivity.enabled) {
      WriteAxisResponseCsv((stage / "sensitivity.csv").string(), res.sensitivity);
      WriteSensitivityPeaksCsv((stage / "sensitivity_peaks.csv").string(), res.sensitivity_peaks);
      if (!res.sensitivity_speed_peaks.empty())
        WriteSensitivitySpeedsCsv((stage / "sensitivity_speeds.csv").string(),
                                  res.sensitivity_speed_peaks);
      WriteAxisResponseCsv((stage / "bode_controller.csv").string(), res.controller_bode);
      WriteAxisResponseCsv((stage / "loop_gain.csv").string(), res.loop_gain);
      WriteAxisResponseCsv((stage / "compliance.csv").string(), res.compliance);
    }

    nlohmann::json j;
    j["study"] = study.name;
    j["description"] = study.description;
    j["run_id"] = info.run_id;
    j["study_file"] = info.study_file;
    j["config_hash"] = info.config_hash;
    j["overrides"] = info.overrides;
    const Provenance prov = CurrentProvenance();
    j["ambsynth_version"] = prov.version;
    j["ambsynth_revision"] = prov.revision;
    const std::string finished = UtcNowIso();
    j["started"] =
        !info.started.empty()
            ? info.started
            : UtcIso(std::time(nullptr) - static_cast<std::time_t>(std::ceil(res.seconds)));
    j["finished"] = finished;
    j["machine"] = {{"hostname", prov.hostname}, {"cores", prov.cores}};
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
      bearings[b.name] = jb;
    }
    if (!study.bearings.empty()) j["bearings"] = bearings;
    if (study.closed_loop.enabled) {
      bool stable = true;
      double zmin = std::numeric_limits<double>::infinity(), amax = -zmin, fmax = zmin;
      int above_max = 0;
      double above_low = 0.0;
      for (const auto& st : res.stability) {
        above_max = std::max(above_max, st.unstable_above_band);
        if (st.unstable_above_band > 0)
          above_low = above_low > 0 ? std::min(above_low, st.lowest_unstable_above_band_hz)
                                    : st.lowest_unstable_above_band_hz;
        stable = stable && st.stable;
        zmin = std::min(zmin, st.min_damping_ratio);
        amax = std::max(amax, st.spectral_abscissa);
        fmax = std::min(fmax, st.max_stable_freq_hz);
      }
      j["stability"] = {{"stable", stable},
                        {"min_damping_ratio", zmin},
                        {"spectral_abscissa_max_per_s", amax},
                        {"max_stable_freq_hz", fmax},
                        {"band_hz", res.closed_loop_band_hz},
                        {"unstable_above_band_max", above_max},
                        {"lowest_unstable_above_band_hz",
                         above_low > 0 ? nlohmann::json(above_low) : nlohmann::json(nullptr)}};
      j["closed_loop"] = {{"states", res.closed_loop_states},
                          {"reduced_states", res.closed_loop_reduced_states},
                          {"retained_modes", res.closed_loop_modes},
                          {"check_modes", res.closed_loop_check_modes},
                          {"max_convergence_change", res.closed_loop_convergence},
                          {"max_backward_error", res.closed_loop_backward_error}};
      j["model"]["states"] = res.closed_loop_states;
    }
    if (study.sensitivity.enabled) {
      double peak = 0.0;
      std::string worst = "A";
      double at = res.sensitivity_speed;
      for (const auto& p : res.sensitivity_peaks) {
        peak = std::max(peak, p.peak);
        worst = std::max(worst, p.zone);
      }
      nlohmann::json speeds = nlohmann::json::array();
      for (const auto& [w, peaks] : res.sensitivity_speed_peaks) {
        speeds.push_back(RadPerSecToRpm(w));
        for (const auto& p : peaks) {
          if (p.peak > peak) {
            peak = p.peak;
            at = w;
          }
          worst = std::max(worst, p.zone);
        }
      }
      j["sensitivity"] = {{"peak_max", peak},
                          {"zone_worst", worst},
                          {"speed_rpm", RadPerSecToRpm(res.sensitivity_speed)},
                          {"peak_speeds_rpm", speeds},
                          {"peak_max_at_rpm", RadPerSecToRpm(at)}};
    }
    if (study.harmonic_response.enabled) {
      double vmax = 0.0, mmin = std::numeric_limits<double>::infinity(), at = 0.0, rmax = 0.0;
      std::string at_where, zone = "A";
      for (const auto& v : res.harmonic.voltage) {
        vmax = std::max(vmax, v.peak);
        if (std::isfinite(v.margin) && v.margin < mmin) {
          mmin = v.margin;
          at = v.speed;
          at_where = v.bearing + "." + v.axis;
        }
      }
      for (const auto& d : res.harmonic.displacement)
        if (std::isfinite(d.ratio)) {
          rmax = std::max(rmax, d.ratio);
          zone = std::max(zone, d.zone);
        }
      j["voltage"] = {
          {"peak_max_V", vmax},
          {"margin_min", std::isfinite(mmin) ? nlohmann::json(mmin) : nlohmann::json(nullptr)},
          {"at_speed_rpm", RadPerSecToRpm(at)},
          {"at", at_where}};
      j["displacement"] = {{"ratio_max", rmax}, {"zone_worst", zone}};
      j["harmonic_response"] = {{"speeds", study.harmonic_response.options.speeds.size()},
                                {"harmonics", res.harmonic.harmonics}};
    }
    j["analyses"] = res.analyses;
    j["numerics"] = {{"retained_modes", res.retained_modes},
                     {"check_modes", res.check_modes},
                     {"max_convergence_change", res.max_convergence_change},
                     {"max_backward_error", res.max_backward_error},
                     {"refined", study.numerics.refine}};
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
