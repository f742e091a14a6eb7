// CSV tables of a run (the output contract documented in results/README.md).
//
// Columns are never reordered or renamed; new columns are only appended.
// Numbers are written with 10 significant digits (%.10g).
#pragma once

#include <string>
#include <vector>

#include "ambsynth/analysis/campbell.h"
#include "ambsynth/analysis/modal.h"

namespace ambsynth {

/// modes.csv: speed_rpm,mode,freq_hz,damping_ratio,logdec,real_per_s,imag_rad_per_s,whirl,
///            backward_error,convergence_change
void WriteModesCsv(const std::string& path, const std::vector<ModalResult>& results);

/// mode_shapes.csv: speed_rpm,mode,node,body,z_m,x_re,x_im,y_re,y_im,a_re,a_im,b_re,b_im
void WriteModeShapesCsv(const std::string& path, const std::vector<ModalResult>& results,
                        const RotorModel& model);

/// campbell.csv: modes.csv's first eight columns (mode = tracked id) + loop
void WriteCampbellCsv(const std::string& path, const CampbellResult& campbell,
                      const std::string& loop);

/// critical_speeds.csv: harmonic,mode,speed_rpm,freq_hz,whirl
void WriteCriticalSpeedsCsv(const std::string& path, const std::vector<CriticalSpeed>& cs);

/// ucs_map.csv: stiffness_N_per_m,order,speed_rpm,freq_hz,whirl
void WriteUcsCsv(const std::string& path, const std::vector<UcsPoint>& ucs);

}  // namespace ambsynth
