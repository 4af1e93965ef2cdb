// The stop scans of a synthetic room (afm/synth.h) as afmd's scans: what a
// robot walking afm-synth's camera path would send, for tests, benchmarks
// and experiments on the World.
#ifndef AFMD_SYNTH_SCANS_H
#define AFMD_SYNTH_SCANS_H

#include "world.h"

#include "afm/synth.h"

#include <string>
#include <vector>

namespace afmd {

// The room p describes (p.keep_stop_scans is set here), up to `most` of
// its stop scans in path order (stops that see nothing are left out),
// each with its sensor origin and max_range (<= 0: the camera's range
// plus half a metre). Throws std::runtime_error when the room cannot be
// made.
std::vector<Scan> synth_scans(afm_synth_params_t p, size_t most = static_cast<size_t>(-1), double max_range = 0);

} // namespace afmd

#endif
