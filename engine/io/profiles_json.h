// profiles.json: the gap profiles (velocity, packing fraction, contact stress per 1 D bin from
// y_b) averaged over a strain window, normally the steady window of summary.json.
#pragma once
#include <nlohmann/json.hpp>

#include "engine/analysis/gap_profiles.h"

namespace shearlab {

// {"bin_width": 1, "y": [...], "vx": [...], "vx_affine": [...], "phi": [...],
//  "sigma_xy": [...], "sigma_yy": [...], "sigma_xy_drag": [...], "sigma_yy_drag": [...],
//  "samples": n, "from_strain": .., "to_strain": ..};
// y are bin centres relative to y_b; sigma_* are the contact stresses on the bins' mid-planes
// and sigma_*_drag the drag terms that complete them to the walls' stress (gap_profiles.h).
// A value that is not finite (vx of a bin no disk visited) is null.
nlohmann::json profilesJson(const GapProfileSeries& series, double fromStrain, double toStrain);

}  // namespace shearlab
