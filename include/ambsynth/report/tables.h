// CSV tables of a run (the output contract documented in results/README.md).
//
// Columns are never reordered or renamed; new columns are only appended.
// Numbers are written with 10 significant digits (%.10g).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "ambsynth/analysis/campbell.h"
#include "ambsynth/analysis/closed_loop_modal.h"
#include "ambsynth/analysis/frequency_response.h"
#include "ambsynth/analysis/harmonic_response.h"
#include "ambsynth/analysis/modal.h"

namespace ambsynth {

/// modes.csv: speed_rpm,mode,freq_hz,damping_ratio,logdec,real_per_s,imag_rad_per_s,whirl,
///            backward_error,convergence_change
void WriteModesCsv(const std::string& path, const std::vector<ModalResult>& results);

/// mode_shapes.csv: speed_rpm,mode,node,body,z_m,x_re,x_im,y_re,y_im,a_re,a_im,b_re,b_im
void WriteModeShapesCsv(const std::string& path, const std::vector<ModalResult>& results,
                        const RotorModel& model);

/// campbell.csv: modes.csv's first eight columns (mode = tracked id) + loop + label
void WriteCampbellCsv(const std::string& path, const CampbellResult& campbell,
                      const std::string& loop);
/// The same with several parts (open and closed loop) in one file.
void WriteCampbellCsv(const std::string& path,
                      const std::vector<std::pair<const CampbellResult*, std::string>>& parts);
/// stability.csv: speed_rpm,spectral_abscissa_per_s,min_damping_ratio,min_logdec,
///                max_stable_freq_hz,stable
void WriteStabilityCsv(const std::string& path, const std::vector<double>& speeds,
                       const std::vector<StabilityMetrics>& stability);
/// sensitivity.csv / bode_controller.csv: bearing,axis,freq_hz,magnitude,phase_deg
void WriteAxisResponseCsv(const std::string& path, const std::vector<AxisResponse>& responses);
/// frequency_response.csv: input,output,freq_hz,magnitude,phase_deg
void WritePairResponseCsv(const std::string& path, const std::vector<AxisResponse>& responses);
/// harmonic_response.csv, waterfall.csv, voltage_margin.csv, current_margin.csv,
/// displacement_margin.csv (results/README.md).
void WriteHarmonicResponseCsvs(const std::string& dir, const HarmonicResponseResult& r);
/// sensitivity_peaks.csv: bearing,axis,peak,peak_db,freq_hz,zone
void WriteSensitivityPeaksCsv(const std::string& path, const std::vector<SensitivityPeak>& peaks);
/// speed_rpm,bearing,axis,peak,peak_db,freq_hz,zone (analysis sensitivity, peak_speeds).
void WriteSensitivitySpeedsCsv(
    const std::string& path,
    const std::vector<std::pair<double, std::vector<SensitivityPeak>>>& speed_peaks);

/// critical_speeds.csv: harmonic,mode,speed_rpm,freq_hz,whirl
void WriteCriticalSpeedsCsv(const std::string& path, const std::vector<CriticalSpeed>& cs);

/// ucs_map.csv: stiffness_N_per_m,order,speed_rpm,freq_hz,whirl
void WriteUcsCsv(const std::string& path, const std::vector<UcsPoint>& ucs);

}  // namespace ambsynth
