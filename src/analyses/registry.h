// The analysis modules (study/analysis_module.h): each module's header
// (include/ambsynth/analyses/) declares its accessor.
// Private to src/analyses.
#pragma once

#include <cstddef>
#include <string>

#include "ambsynth/analyses/frequency_response.h"
#include "ambsynth/analyses/identification.h"
#include "ambsynth/analyses/model_reduction.h"
#include "ambsynth/analyses/time_simulation.h"
#include "ambsynth/analyses/ucs_map.h"
#include "ambsynth/study/analysis_module.h"

namespace ambsynth {

/// An embedded text (cmake/embed_text.cmake chunks) as one string.
std::string JoinChunks(const char* const* chunks, std::size_t count);

}  // namespace ambsynth
