#include "ambsynth/study/runner.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <stdexcept>

#include "ambsynth/control/digital.h"
#include "ambsynth/core/units.h"
#include "ambsynth/linalg/dense_eigen.h"

namespace ambsynth {

ModalOptions MakeModalOptions(const Study& study, double max_frequency_hz) {
  ModalOptions o;
  o.max_frequency_hz = max_frequency_hz;
  o.modes = study.numerics.modes;
  o.check_modes = study.numerics.check_modes;
  o.shift = study.numerics.modal_shift;
  o.refine = study.numerics.refine;
  return o;
}

AnalysisCache::Stats AnalysisCache::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stats_;
}

template <class T>
std::shared_ptr<const T> AnalysisCache::Get(Lru<T>* lru, const std::string& key,
                                            const std::function<T()>& make, int* hits,
                                            int* misses) {
  return GetShared<T>(
      lru, key, [&make] { return std::make_shared<const T>(make()); }, hits, misses, capacity_);
}

template <class T>
std::shared_ptr<const T> AnalysisCache::GetShared(
    Lru<T>* lru, const std::string& key, const std::function<std::shared_ptr<const T>()>& make,
    int* hits, int* misses, size_t capacity) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    auto& e = lru->entries;
    for (size_t i = 0; i < e.size(); ++i)
      if (e[i].first == key) {
        auto hit = e[i];
        e.erase(e.begin() + static_cast<std::ptrdiff_t>(i));
        e.push_back(hit);
        ++*hits;
        return hit.second;
      }
    ++*misses;
  }
  // Built outside the lock (two threads may build the same entry once each;
  // both results are equal, the second insert replaces the first).
  auto value = make();
  std::lock_guard<std::mutex> lock(mutex_);
  auto& e = lru->entries;
  for (size_t i = 0; i < e.size(); ++i)
    if (e[i].first == key) {
      e.erase(e.begin() + static_cast<std::ptrdiff_t>(i));
      break;
    }
  e.emplace_back(key, value);
  while (e.size() > capacity) e.erase(e.begin());
  return value;
}

std::shared_ptr<const RotorModel> AnalysisCache::GetModel(const std::string& key,
                                                          const std::function<RotorModel()>& make) {
  return Get(&models_, key, make, &stats_.model_hits, &stats_.model_misses);
}

std::shared_ptr<const AnalysisCache::Structure> AnalysisCache::GetStructure(
    const std::string& key, const std::function<Structure()>& make) {
  return Get(&structures_, key, make, &stats_.structure_hits, &stats_.structure_misses);
}

std::shared_ptr<const StabilityCounter> AnalysisCache::GetCounter(
    const std::string& key, const std::function<std::shared_ptr<const StabilityCounter>()>& make) {
  return GetShared(&counters_, key, make, &stats_.counter_hits, &stats_.counter_misses,
                   std::max<size_t>(capacity_, kCounterCapacity));
}

bool AnalysisCache::SeenBefore(const std::string& key) {
  std::lock_guard<std::mutex> lock(mutex_);
  return !seen_.insert(key).second;
}

std::shared_ptr<const ClosedLoopBasis> AnalysisCache::GetBasis(
    const std::string& key, const std::function<ClosedLoopBasis()>& make) {
  return Get(&bases_, key, make, &stats_.basis_hits, &stats_.basis_misses);
}

void CacheKey::Field(std::string_view name, char type, const std::string& value) {
  text_ += fmt::format("{}={}:{}:{};", name, type, value.size(), value);
}
CacheKey& CacheKey::Add(std::string_view name, const std::string& value) {
  Field(name, 's', value);
  return *this;
}
CacheKey& CacheKey::Add(std::string_view name, double value) {
  Field(name, 'd', fmt::format("{:.17g}", value));
  return *this;
}
CacheKey& CacheKey::Add(std::string_view name, int value) {
  Field(name, 'i', std::to_string(value));
  return *this;
}
CacheKey& CacheKey::Add(std::string_view name, const SpringSpec& sp) {
  CacheKey k;
  k.Add("name", sp.name).Add("node_i", sp.node_i).Add("node_j", sp.node_j);
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j)
      k.Add(fmt::format("k{}{}", i, j), sp.k(i, j)).Add(fmt::format("c{}{}", i, j), sp.c(i, j));
  k.Add("k_tilt", sp.k_tilt).Add("c_tilt", sp.c_tilt);
  Field(name, 'S', k.text());
  return *this;
}

CacheKey ModelKey(const Study& study) {
  CacheKey k;
  k.Add("structure", study.structure_key).Add("short", study.model.short_element_ratio);
  for (const auto& sp : study.model.springs) k.Add("spring", sp);
  return k;
}

CacheKey StructureKey(const Study& study) {
  // The bearings' names decide which springs are removed.
  CacheKey k;
  k.Add("structure", study.structure_key).Add("short", study.model.short_element_ratio);
  for (const auto& b : study.bearings) k.Add("bearing", b.name);
  return k;
}

CacheKey ClosedLoopBasisKey(const CacheKey& structure, const std::vector<SpringSpec>& nominal,
                            const ClosedLoopModalOptions& options, double band_hz) {
  CacheKey k;
  k.Add("structure", structure.text());
  for (const auto& sp : nominal) k.Add("nominal", sp);
  k.Add("modes", options.modes).Add("check_modes", options.check_modes);
  k.Add("shift", options.shift).Add("band_hz", band_hz);
  return k;
}

CacheKey LoopPlantKey(const CacheKey& basis, const ClosedLoopDefinition& def, bool sampled,
                      double omega, int modes) {
  CacheKey k;
  k.Add("basis", basis.text()).Add("sampled", sampled ? 1 : 0).Add("omega", omega);
  k.Add("modes", modes);
  for (size_t b = 0; b < def.bearings.size(); ++b) {
    const BearingSpec& bs = def.bearings[b];
    const Actuator act(bs.actuator);
    const Amplifier amp(bs.amplifier, act.Resistance(), act.Inductance());
    k.Add("rotor_node", bs.rotor_node).Add("stator_node", bs.stator_node);
    k.Add("frame_angle", bs.frame_angle).Add("Ki", act.Ki()).Add("Ks", act.Ks());
    k.Add("R", act.Resistance()).Add("L", act.Inductance()).Add("Kb", act.BackEmfCoefficient());
    k.Add("eddy", bs.actuator.eddy_current_corner);
    k.Add("amp_loop_gain", amp.LoopGain()).Add("amp_gain", amp.gain());
    k.Add("amp_delay", bs.amplifier.delay).Add("amp_delay_order", bs.amplifier.delay_order);
    for (const SensorSpec* sn : {&bs.sensor_x, &bs.sensor_y}) {
      k.Add("sensor_gain", sn->gain).Add("sensor_bandwidth", sn->bandwidth_hz);
      k.Add("sensor_node", sn->node).Add("sensor_reference", sn->reference_node);
      k.Add("sensor_angle", sn->angle);
    }
  }
  for (const ControllerSpec& c : def.controllers) {
    const DigitalSpec& d = c.digital;
    k.Add("sample_rate", d.sample_rate_hz).Add("computation_delay", d.computation_delay);
    k.Add("anti_alias", d.anti_alias_hz).Add("anti_alias_order", d.anti_alias_order);
  }
  return k;
}

namespace {

AnalysisCache::Structure MakeStructure(const Study& study) {
  AnalysisCache::Structure st;
  RotorModelSpec spec = study.model;
  std::vector<SpringSpec> kept;
  for (const auto& sp : spec.springs) {
    bool is_bearing = false;
    for (const auto& b : study.bearings) is_bearing |= b.name == sp.name;
    if (!is_bearing) kept.push_back(sp);
  }
  spec.springs = kept;
  auto model = std::make_shared<const RotorModel>(spec);
  const RotorModel& m = *model;
  st.M = m.Restrict(m.M());
  st.K = m.Restrict(m.K());
  st.C = m.Restrict(m.C());
  st.G = m.Restrict(m.G());
  if (m.Kc().nonZeros() > 0) st.Kc = m.Restrict(m.Kc());
  st.free_index.assign(m.dof(), -1);
  for (size_t i = 0; i < m.free_dofs().size(); ++i)
    st.free_index[m.free_dofs()[i]] = static_cast<int>(i);
  st.model = std::move(model);
  return st;
}

}  // namespace

ClosedLoopSetup MakeClosedLoopSetup(const Study& study, AnalysisCache* cache) {
  ClosedLoopSetup s;
  const CacheKey structure_key = StructureKey(study);
  std::shared_ptr<const AnalysisCache::Structure> structure =
      cache ? cache->GetStructure(structure_key.text(), [&] { return MakeStructure(study); })
            : std::make_shared<const AnalysisCache::Structure>(MakeStructure(study));
  s.model = structure->model;
  const RotorModel& m = *s.model;
  ClosedLoopDefinition& d = s.def;
  d.M = structure->M;
  d.K = structure->K;
  d.C = structure->C;
  d.G = structure->G;
  d.Kc = structure->Kc;
  d.free_index = structure->free_index;
  d.bearings = study.bearings;
  d.controllers = study.controllers;
  d.nodes = m.nodes();
  // Inputs and outputs at the bearings (force, displacement).
  DefaultSignalNodes(study.bearings, &d.force_nodes, &d.output_nodes);
  for (const auto& im : study.disturbances.imbalance)
    if (std::find(d.force_nodes.begin(), d.force_nodes.end(), im.node) == d.force_nodes.end())
      d.force_nodes.push_back(im.node);
  // Signals at further nodes (a disk, a seal): the harmonic response's nodes
  // and those the analysis modules ask for.
  std::vector<int> more_force, more_output;
  if (study.harmonic_response.enabled)
    for (const auto& rn : study.harmonic_response.options.nodes) more_output.push_back(rn.node);
  for (const ModuleAnalysis& mod : study.modules)
    mod.module->SignalNodes(*mod.options, &more_force, &more_output);
  for (int n : more_force)
    if (std::find(d.force_nodes.begin(), d.force_nodes.end(), n) == d.force_nodes.end())
      d.force_nodes.push_back(n);
  for (int n : more_output)
    if (std::find(d.output_nodes.begin(), d.output_nodes.end(), n) == d.output_nodes.end())
      d.output_nodes.push_back(n);
  std::vector<SpringSpec>& nominal = s.nominal;
  s.structure_key = structure_key;
  for (size_t b = 0; b < study.bearings.size(); ++b) {
    const BearingSpec& bs = study.bearings[b];
    const Actuator act(bs.actuator);
    SpringSpec sp;
    sp.name = bs.name;
    sp.node_i = bs.rotor_node;
    sp.node_j = bs.stator_node;
    for (int a = 0; a < 2; ++a) {
      const SensorSpec& sn = a == 0 ? bs.sensor_x : bs.sensor_y;
      const double k =
          act.Ki() * bs.amplifier.gain * sn.gain * study.controllers[2 * b + a].kp - act.Ks();
      // verdict: count: Ks, so that the basis does not depend on the
      // controllers (and the base study's, when the engine gives it, so that
      // it does not depend on the actuator geometry either).
      const bool base_ks = study.closed_loop.basis_ks.size() == study.bearings.size();
      sp.k(a, a) = !study.closed_loop.count && k > 0
                       ? k
                       : (base_ks ? study.closed_loop.basis_ks[b] : act.Ks());
    }
    nominal.push_back(sp);
  }
  s.basis_K = m.K() + m.SpringStiffness(nominal);
  return s;
}

double MaxClosedLoopSpeed(const Study& study) {
  double top = 0.0;
  for (double w : study.closed_loop.speeds) top = std::max(top, w);
  if (study.sensitivity.enabled) top = std::max(top, study.sensitivity.speed);
  for (double w : study.sensitivity.peak_speeds) top = std::max(top, w);
  for (double w : study.harmonic_response.options.speeds) top = std::max(top, w);
  for (const ModuleAnalysis& m : study.modules)
    if (m.module->stage() == AnalysisStage::kClosedLoop)
      top = std::max(top, m.module->TopSpeed(*m.options));
  return top;
}

ClosedLoopModalOptions MakeClosedLoopOptions(const Study& study) {
  ClosedLoopModalOptions o;
  o.band_hz = study.closed_loop.band_hz;
  if (!(o.band_hz > 0))
    o.band_hz = DefaultStabilityBandHz(study.controllers, MaxClosedLoopSpeed(study));
  o.modes = study.numerics.modes;
  o.check_modes = study.numerics.closed_loop_check_modes;
  o.shift = study.numerics.modal_shift;
  o.exclusions = study.closed_loop.exclusions;
  o.delay_model = study.numerics.sampled_data_delay_model;
  return o;
}

bool HasStaticLoad(const Study& study) {
  if (study.bearings.empty()) return false;
  if (study.model.gravity[0] != 0.0 || study.model.gravity[1] != 0.0) return true;
  for (const auto& b : study.bearings)
    if (b.actuator.static_load > 0) return true;
  return false;
}

void ClosedLoopVerdictWarnings(const RunResults& res, std::vector<std::string>* warnings) {
  const StabilityOverSpeed v = SummariseStability(res.closed_loop_speeds, res.stability);
  int close_calls = 0, close_speeds = 0;
  for (const StabilityMetrics& s : res.stability)
    if (s.close_calls > 0) {
      close_calls = std::max(close_calls, s.close_calls);
      ++close_speeds;
    }
  if (close_calls > 0)
    warnings->push_back(fmt::format(
        "closed loop: stable, but at {} speed(s) up to {} root(s) lie within damping ratio {:g} "
        "of the boundary; the exact sampled-data loop has no full model to refine them on, so "
        "the reduced model decided them (check with more modes or the delay model)",
        close_speeds, close_calls, kCloseCallDamping));
  if (res.closed_loop_counted) {
    if (!v.stable)
      warnings->push_back(fmt::format(
          "closed loop (counted verdict): UNSTABLE at {} of {} speeds ({:.0f}-{:.0f} rpm), up to "
          "{} unstable root(s){}",
          v.unstable_speeds, res.stability.size(), RadPerSecToRpm(v.first_unstable_speed),
          RadPerSecToRpm(v.last_unstable_speed), v.unstable_modes_max,
          v.unconverged_speeds > 0 ? "; the verdict changes with the number of modes" : ""));
    return;
  }
  if (!v.stable && v.unstable_speeds > 0)
    warnings->push_back(fmt::format(
        "closed loop: UNSTABLE at {} of {} speeds ({:.0f}-{:.0f} rpm); worst mode {:.1f} Hz ({}), "
        "damping ratio {:.3g} % (Re = {:.4g} 1/s) at {:.0f} rpm; lowest unstable mode {:.1f} Hz",
        v.unstable_speeds, res.stability.size(), RadPerSecToRpm(v.first_unstable_speed),
        RadPerSecToRpm(v.last_unstable_speed), v.worst_freq_hz, v.worst_label,
        100.0 * v.worst_damping_ratio, v.worst_real, RadPerSecToRpm(v.worst_speed),
        v.lowest_unstable_hz));
  if (v.unconverged_speeds > 0)
    warnings->push_back(fmt::format(
        "closed loop: the verdict changes between {} retained modes and the finer level of {} at "
        "{} speed(s): the loop is not stable until it agrees; raise numerics.modes",
        res.closed_loop_modes, res.closed_loop_check_modes, v.unconverged_speeds));
  if (v.undecided_max > 0)
    warnings->push_back(fmt::format(
        "closed loop: up to {} mode(s) at a speed move by more than their distance to the "
        "imaginary axis between {} and {} retained modes (stability.csv `undecided`): their "
        "sign is not settled; raise numerics.modes",
        v.undecided_max, res.closed_loop_modes, res.closed_loop_check_modes));
  // Per exclusion: how many modes it took out, refused, and unstable ones it hides.
  for (size_t e = 0; e < res.closed_loop_exclusions.size(); ++e) {
    const ModeExclusion& ex = res.closed_loop_exclusions[e];
    int refused = 0, hidden_unstable = 0;
    double worst_gain = 0.0, worst_f = 0.0, worst_rpm = 0.0, hidden_f = 0.0;
    for (const auto& pt : res.closed_campbell.points)
      for (const Mode& md : pt.modes) {
        if (md.exclusion != static_cast<int>(e)) continue;
        if (!md.excluded) {
          ++refused;
          if (!(md.loop_gain_peak <= worst_gain)) {
            worst_gain = md.loop_gain_peak;
            worst_f = md.freq_hz;
            worst_rpm = RadPerSecToRpm(pt.speed);
          }
        } else if (md.unstable) {
          if (hidden_unstable++ == 0 || md.freq_hz < hidden_f) hidden_f = md.freq_hz;
        }
      }
    if (refused > 0)
      warnings->push_back(fmt::format(
          "closed loop: exclusion {} (\"{}\") refused for {} mode(s) over the speeds: not "
          "gain-stabilised (|L| up to {:.1f} dB at {:.1f} Hz, {:.0f} rpm, against {:.1f} dB); "
          "they stay in the verdict",
          e + 1, ex.reason, refused, 20.0 * std::log10(worst_gain), worst_f, worst_rpm,
          20.0 * std::log10(ex.max_loop_gain)));
    if (hidden_unstable > 0)
      warnings->push_back(fmt::format(
          "closed loop: exclusion {} (\"{}\") takes out {} unstable mode(s) (lowest {:.1f} Hz); "
          "they are gain-stabilised, so the loop cannot change them: the structure itself is "
          "unstable there",
          e + 1, ex.reason, hidden_unstable, hidden_f));
  }
}

namespace {
void Accumulate(const ModalResult& r, RunResults* out) {
  out->max_convergence_change = std::max(out->max_convergence_change, r.max_convergence_change);
  out->max_unrefined_convergence_change =
      std::max(out->max_unrefined_convergence_change, r.max_unrefined_convergence_change);
  out->max_backward_error = std::max(out->max_backward_error, r.max_backward_error);
  out->unrefined_modes += r.unrefined;
  out->refused_modes += static_cast<int>(r.refused.size());
  out->retained_modes = std::max(out->retained_modes, r.retained_modes);
  out->check_modes = std::max(out->check_modes, r.check_modes);
  if (!r.ok)
    out->warnings.push_back(
        fmt::format("modal solve at {:.6g} rad/s failed: {}", r.speed, r.message));
}
// One warning per analysis whose solves refused reduced eigenvalues
// (analysis/modal.h "Refine or refuse").
void RefusedModesWarning(const char* analysis, const std::vector<ModalResult>& results,
                         std::vector<std::string>* warnings) {
  int count = 0;
  const Mode* worst = nullptr;
  double at = 0.0;
  for (const auto& r : results)
    for (const auto& m : r.refused) {
      ++count;
      if (!worst || m.backward_error > worst->backward_error) {
        worst = &m;
        at = r.speed;
      }
    }
  if (count == 0) return;
  warnings->push_back(fmt::format(
      "{}: {} eigenvalue(s) of the reduced model in the band did not refine to an eigenpair of "
      "the full model and are not reported as modes (worst: {:.4g} Hz, damping ratio {:.3g}, "
      "at {:.6g} rpm, backward error {:.1e}): artefacts of the modal truncation or modes it "
      "cannot resolve; numerics.modes above {} would show which",
      analysis, count, worst->freq_hz, worst->damping_ratio, RadPerSecToRpm(at),
      worst->backward_error, results.front().retained_modes));
}
}  // namespace

namespace {

// The port-form plant (ClosedLoopModalSolver::PortPlant) depends on the
// basis, the speed, the modes, the bearings' nodes and frames, the sensors and
// the anti-alias filters: not on the actuators, amplifiers or controllers.
std::string PortPlantKey(const std::string& basis_key, const ClosedLoopDefinition& def,
                         double omega, int modes) {
  CacheKey k;
  k.Add("ports", basis_key).Add("omega", omega).Add("modes", modes);
  for (const BearingSpec& bs : def.bearings) {
    k.Add("rotor_node", bs.rotor_node).Add("stator_node", bs.stator_node);
    k.Add("frame_angle", bs.frame_angle);
    for (const SensorSpec* sn : {&bs.sensor_x, &bs.sensor_y}) {
      k.Add("sensor_gain", sn->gain).Add("sensor_bandwidth", sn->bandwidth_hz);
      k.Add("sensor_node", sn->node).Add("sensor_reference", sn->reference_node);
      k.Add("sensor_angle", sn->angle);
    }
  }
  for (const ControllerSpec& c : def.controllers)
    k.Add("anti_alias", c.digital.anti_alias_hz)
        .Add("anti_alias_order", c.digital.anti_alias_order);
  return k.text();
}

// The verdict at `omega` by the certified root count at the retained and the
// check level (the same two levels and agreement rule as the eigen verdict),
// each counter cached per plant; close calls (roots within kCloseCallDamping
// of the boundary) are decided on the full model and an uncertified count
// falls back to eigenvalues (DecideCount). No modes: the damping metrics are NaN.
StabilityMetrics CountedStability(const ClosedLoopModalSolver& solver, const std::string& basis_key,
                                  double omega, AnalysisCache* cache, CountStats* stats) {
  const ClosedLoopDefinition& def = solver.definition();
  const bool sampled = solver.sampled();
  const std::vector<ControllerBlocks> k = AnalysedControllerBlocks(solver, def.controllers, omega);
  StabilityCountOptions co;
  co.w_ref = 2.0 * kPi * solver.band_hz();
  co.unstable_tolerance = solver.options().unstable_tolerance;
  StabilityMetrics s;
  s.spectral_abscissa = s.min_damping_ratio = s.min_logdec = s.max_stable_freq_hz =
      std::numeric_limits<double>::quiet_NaN();
  s.worst_freq_hz = s.worst_real = s.worst_damping_ratio = std::numeric_limits<double>::quiet_NaN();
  s.worst_label = "";
  int counts[2] = {0, 0};
  const int levels[2] = {solver.retained_modes(), solver.check_modes()};
  // The full model of this design at omega, for close calls (continuous loops).
  std::optional<Descriptor> full_model;
  const std::function<Descriptor()> full = [&] {
    if (!full_model) full_model = ToDescriptor(AssembleClosedLoop(def, omega));
    return *full_model;
  };
  for (int level = 0; level < 2; ++level) {
    const int m = levels[level];
    // The finer level checks a stable verdict; an unstable retained level is
    // not stable whatever the finer one says (its count stays 0, not taken).
    if (level == 1 && (m <= levels[0] || counts[0] > 0)) {
      counts[1] = m <= levels[0] ? counts[0] : 0;
      break;
    }
    // A plant's first design (and every design without a cache) is decided
    // by the eigenvalues of its analysed loop; the counter is built for the
    // second and serves the rest. Close calls go to the full model either way.
    //
    // Continuous loops: a design whose plant is new but whose port-form plant
    // (the loop split at the actuators too) was seen before, another actuator
    // geometry, is counted on the port-form counter of that plant.
    const std::string key =
        LoopPlantKey(CacheKey().Add("basis", basis_key), def, sampled, omega, m).text();
    const bool plant_seen = cache && cache->SeenBefore(key);
    const std::string port_key = sampled ? std::string() : PortPlantKey(basis_key, def, omega, m);
    const bool ports_seen = !sampled && cache && cache->SeenBefore(port_key);
    std::shared_ptr<const StabilityCounter> counter;
    const bool report = level == 1 || levels[1] <= levels[0];
    const double tol = solver.options().unstable_tolerance;
    DecidedCount d;
    if (plant_seen) {
      counter = cache->GetCounter(key, [&] {
        return std::make_shared<const StabilityCounter>(solver.Plant(omega, m), k, co);
      });
      d = DecideCount(counter.get(), counter->plant(), k, full, report, tol);
    } else if (ports_seen) {
      const std::vector<AxisDesign> design = AxisDesigns(k, def.bearings);  // k realised above
      counter = cache->GetCounter(port_key, [&] {
        StabilityCountOptions po = co;
        po.memo_level = 13;  // 3 rows per axis: the memo is 3x larger per point
        return std::make_shared<const StabilityCounter>(solver.PortPlant(omega, m), design, po);
      });
      d = DecideCount(counter.get(), counter->plant(), design, full, report, tol);
    } else {
      d = DecideCount(nullptr, solver.Plant(omega, m), k, full, report, tol);
    }
    counts[level] = d.unstable;
    s.close_calls = std::max(s.close_calls, d.close_calls);
    if (!counter) continue;
    stats->counts += d.counts;
    stats->points += d.points;
    stats->refined += d.refined;
    if (d.full_eigen) ++stats->full_model;
    stats->close_calls += d.close_calls;
    if (counter->ports()) ++stats->ports;
    if (d.reduced_eigen) {
      ++stats->escalated;
      if (!d.reason.empty() && stats->reasons.size() < 5)
        stats->reasons.push_back(
            fmt::format("{:.6g} rpm, {} modes: {}", RadPerSecToRpm(omega), m, d.reason));
    }
  }
  s.unstable_modes = counts[0];
  s.check_unstable_modes = counts[1];
  s.verdict_converged = counts[0] > 0 || counts[1] == 0;
  s.stable = counts[0] == 0 && counts[1] == 0;
  return s;
}

}  // namespace

RunResults RunAnalyses(const Study& study, AnalysisCache* cache) {
  const auto t0 = std::chrono::steady_clock::now();
  RunResults out;
  if (cache) {
    const std::string key = ModelKey(study).text();
    out.model = cache->GetModel(key, [&] { return RotorModel(study.model); });
  } else {
    out.model = std::make_shared<const RotorModel>(study.model);
  }
  const RotorModel& model = *out.model;
  out.warnings = study.input_warnings;
  out.warnings.insert(out.warnings.end(), model.warnings().begin(), model.warnings().end());
  for (const auto& b : study.bearings)
    for (const auto& w : BearingWarnings(b))
      out.warnings.push_back(fmt::format("bearing '{}': {}", b.name, w));
  if (HasStaticLoad(study)) {
    try {
      out.static_loads = StaticBearingLoads(
          model, study.bearings, Eigen::Vector2d(study.model.gravity[0], study.model.gravity[1]));
    } catch (const std::runtime_error& e) {
      out.warnings.push_back(e.what());
    }
    for (size_t i = 0; i < out.static_loads.size(); ++i) {
      const BearingStaticLoad& s = out.static_loads[i];
      if (s.ratio > 1.0)
        out.warnings.push_back(fmt::format(
            "bearing '{}': carrying its static load of {:.4g} N{} needs a control current of "
            "{:.3g} A, above the {:.3g} A available ({}{}): the linearised Ki, Ks model does not "
            "describe the loaded bearing and no control current is left for dynamics; raise "
            "the bias or the pole area, or narrow the gap (metric static_load.current_ratio_max)",
            s.bearing, s.force, s.declared ? " (declared)" : " (gravity)", s.required_current,
            s.available_current, s.limit,
            s.limit == "bias" ? fmt::format(" {:.3g} A: beyond it one magnet is off",
                                            study.bearings[i].actuator.bias_current)
                              : ""));
    }
  }

  if (study.modal.enabled) {
    ModalSolver solver(model, MakeModalOptions(study, study.modal.max_frequency_hz));
    for (double w : study.modal.speeds) {
      out.modal.push_back(solver.Solve(w));
      Accumulate(out.modal.back(), &out);
    }
    out.retained_modes = std::max(out.retained_modes, solver.retained_modes());
    out.check_modes = std::max(out.check_modes, solver.check_modes());
    RefusedModesWarning("modal", out.modal, &out.warnings);
    out.analyses.push_back("modal");
  }
  if (study.campbell.enabled) {
    ModalSolver solver(model, MakeModalOptions(study, study.campbell.max_frequency_hz));
    CampbellOptions co;
    co.speeds = study.campbell.speeds;
    co.mac_threshold = study.campbell.mac_threshold;
    out.campbell = Campbell(solver, co);
    for (const auto& p : out.campbell.points) Accumulate(p, &out);
    out.retained_modes = std::max(out.retained_modes, solver.retained_modes());
    out.check_modes = std::max(out.check_modes, solver.check_modes());
    RefusedModesWarning("campbell", out.campbell.points, &out.warnings);
    out.analyses.push_back("campbell");
    if (study.critical_speeds.enabled) {
      // Only confirmed crossings are reported; the others are warnings.
      for (const auto& c : CriticalSpeeds(solver, out.campbell, study.critical_speeds.harmonics)) {
        if (c.converged) {
          out.critical_speeds.push_back(c);
        } else {
          out.warnings.push_back(fmt::format(
              "possible {}X crossing of mode {} near {:.1f} rpm not confirmed (the tracked mode "
              "jumps there; refine the speed grid)",
              c.harmonic, c.mode, c.speed * 60.0 / (2.0 * 3.14159265358979323846)));
        }
      }
      out.analyses.push_back("critical_speeds");
    }
  }
  const auto run_modules = [&](AnalysisStage stage, const ClosedLoopDefinition* loop,
                               const ClosedLoopModalSolver* solver) {
    const AnalysisRunContext context{study, model, cache, loop, solver, &out.warnings};
    for (const ModuleAnalysis& m : study.modules) {
      if (m.module->stage() != stage) continue;
      out.modules.push_back({m.module, m.module->Run(*m.options, context)});
      out.analyses.emplace_back(m.module->name());
    }
  };
  run_modules(AnalysisStage::kStructure, nullptr, nullptr);
  const bool loop_modules = std::any_of(
      study.modules.begin(), study.modules.end(),
      [](const ModuleAnalysis& m) { return m.module->stage() == AnalysisStage::kClosedLoop; });
  if (study.closed_loop.enabled || study.sensitivity.enabled || study.harmonic_response.enabled ||
      loop_modules) {
    ClosedLoopSetup setup = MakeClosedLoopSetup(study, cache);
    // The eigen-analysis decides the closed-loop verdict and whether the
    // steady-state results (sensitivity, harmonic response) at a speed are
    // valid at all.
    const ClosedLoopModalOptions options = MakeClosedLoopOptions(study);
    const double band = options.band_hz;
    const auto make = [&] {
      return ComputeClosedLoopBasis(*setup.model, setup.basis_K, options, band);
    };
    const std::string key =
        ClosedLoopBasisKey(setup.structure_key, setup.nominal, options, band).text();
    const ClosedLoopModalSolver solver(
        *setup.model, setup.def,
        cache ? cache->GetBasis(key, make) : std::make_shared<const ClosedLoopBasis>(make()),
        options);
    if (!solver.ok()) throw std::runtime_error("closed-loop basis failed: " + solver.message());
    std::vector<std::pair<double, bool>> stable_at;  // speeds decided so far
    const auto stable = [&](double w) {
      for (const auto& [s2, ok] : stable_at)
        if (s2 == w) return ok;
      const bool ok = solver.StableAt(w);
      stable_at.emplace_back(w, ok);
      return ok;
    };
    if (study.closed_loop.enabled) {
      std::vector<ModalResult> points;
      out.closed_loop_speeds = study.closed_loop.speeds;
      const bool counted = study.closed_loop.count && study.closed_loop.evaluation;
      for (double w : study.closed_loop.speeds) {
        if (counted) {
          out.stability.push_back(CountedStability(solver, key, w, cache, &out.counts));
          stable_at.emplace_back(w, out.stability.back().stable);
          continue;
        }
        ClosedLoopModalResult r = solver.Solve(w);
        if (!r.modal.ok) {
          out.warnings.push_back(fmt::format("closed-loop solve at {:.6g} rpm failed: {}",
                                             RadPerSecToRpm(w), r.modal.message));
          r.stability.stable = false;
        }
        stable_at.emplace_back(w, r.stability.stable);
        out.stability.push_back(r.stability);
        out.closed_loop_states = std::max(out.closed_loop_states, r.states);
        out.closed_loop_reduced_states = std::max(out.closed_loop_reduced_states, r.reduced_states);
        out.closed_loop_convergence =
            std::max(out.closed_loop_convergence, r.modal.max_convergence_change);
        out.closed_loop_backward_error =
            std::max(out.closed_loop_backward_error, r.modal.max_backward_error);
        points.push_back(std::move(r.modal));
      }
      out.closed_loop_modes = solver.retained_modes();
      out.closed_loop_check_modes = solver.check_modes();
      out.closed_loop_band_hz = solver.band_hz();
      out.closed_loop_exclusions = options.exclusions;
      out.closed_loop_counted = counted;
      if (!counted)
        out.closed_campbell =
            TrackModes(std::move(points), study.closed_loop.mac_threshold, solver.mac_length());
      ClosedLoopVerdictWarnings(out, &out.warnings);
      out.analyses.push_back("closed_loop");
    }
    for (size_t j = 0; j < study.controllers.size(); ++j)
      for (const std::string& w : NyquistWarnings(study.controllers[j], MaxClosedLoopSpeed(study)))
        if (std::find(out.warnings.begin(), out.warnings.end(), "digital controller: " + w) ==
            out.warnings.end())
          out.warnings.push_back("digital controller: " + w);
    if (study.sensitivity.enabled) {
      const double w0 = study.sensitivity.speed;
      out.sensitivity_speed = w0;
      SensitivityAndCompliance(setup.def, w0, study.sensitivity.frequencies, &out.sensitivity,
                               &out.compliance);
      // The sharp peaks sit at lightly damped closed-loop modes: refine there.
      const ClosedLoopModalResult at = solver.Solve(w0);
      out.sensitivity_valid = at.stability.stable;
      stable_at.emplace_back(w0, at.stability.stable);
      out.sensitivity_peaks = RefinedSensitivityPeaks(setup.def, w0, out.sensitivity,
                                                      at.modal.modes, at.expansion.get());
      out.controller_bode = ControllerBode(setup.def, w0, study.sensitivity.frequencies);
      out.loop_gain = LoopGain(out.sensitivity);
      out.margins = ComputeLoopMargins(out.sensitivity);
      if (!out.sensitivity_valid) {
        InvalidateSensitivityPeaks(&out.sensitivity_peaks);
        out.warnings.push_back(fmt::format(
            "sensitivity: not applicable at {:.0f} rpm: the loop is unstable there (ISO 14839-3 "
            "zones and margins need a stable loop); the curves are written for diagnosis only",
            RadPerSecToRpm(w0)));
      }
      for (double w : study.sensitivity.peak_speeds) {
        const std::vector<AxisResponse> sw =
            Sensitivity(setup.def, w, study.sensitivity.frequencies);
        const ClosedLoopModalResult r = solver.Solve(w);
        std::vector<SensitivityPeak> peaks =
            RefinedSensitivityPeaks(setup.def, w, sw, r.modal.modes, r.expansion.get());
        if (!r.stability.stable) {
          InvalidateSensitivityPeaks(&peaks);
          out.warnings.push_back(fmt::format(
              "sensitivity: not applicable at {:.0f} rpm (peak_speeds): the loop is unstable there",
              RadPerSecToRpm(w)));
        }
        out.sensitivity_speed_peaks.emplace_back(w, std::move(peaks));
      }
      out.analyses.push_back("sensitivity");
    }
    if (study.harmonic_response.enabled) {
      out.harmonic = HarmonicResponse(setup.def, study.disturbances.imbalance,
                                      study.disturbances.runout, study.harmonic_response.options);
      int invalid = 0;
      double first = 0.0, last = 0.0;
      for (double w : study.harmonic_response.options.speeds)
        if (!stable(w)) {
          if (invalid++ == 0) first = w;
          last = w;
        }
      if (invalid > 0) {
        MarkInvalidSpeeds(&out.harmonic, stable_at);
        out.warnings.push_back(fmt::format(
            "harmonic response: no steady state at {} of {} speeds ({:.0f}-{:.0f} rpm): the loop "
            "is unstable there; those rows are marked valid=false and left out of the peaks and "
            "margins",
            invalid, study.harmonic_response.options.speeds.size(), RadPerSecToRpm(first),
            RadPerSecToRpm(last)));
      }
      out.api617 = Api617Assessment(out.harmonic, study.harmonic_response.options);
      for (const Api617Peak& p : out.api617)
        if (!p.resolved)
          out.warnings.push_back(
              fmt::format("API 617: the imbalance response at {} peaks at "
                          "{:.0f} rpm; {}",
                          p.location, RadPerSecToRpm(p.speed), p.note));
      for (const Api617Peak& p : out.api617)
        if (!p.meets)
          out.warnings.push_back(fmt::format(
              "API 617: the imbalance response at {} peaks at {:.0f} rpm (AF {:.3g}){}", p.location,
              RadPerSecToRpm(p.speed), p.amplification_factor,
              std::isfinite(p.separation_margin_required)
                  ? fmt::format(": separation margin {:.1f} % against the {:.1f} % required",
                                100.0 * p.separation_margin, 100.0 * p.separation_margin_required)
                  : ": " + p.note));
      out.analyses.push_back("harmonic_response");
    }
    run_modules(AnalysisStage::kClosedLoop, &setup.def, &solver);
    out.loop_model = std::move(setup.model);
  }
  // Only unrefined eigenvalues depend on the basis: a refined eigenpair is
  // exact to its backward error however far its reduced estimate moved.
  if (out.max_unrefined_convergence_change > 1e-2)
    out.warnings.push_back(fmt::format(
        "unrefined in-band eigenvalues changed by up to {:.2e} (relative) between {} and {} "
        "retained modes; raise numerics.modes (or leave numerics.refine on)",
        out.max_unrefined_convergence_change, out.check_modes, out.retained_modes));
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace ambsynth
