#include "profiles_json.h"

#include <cmath>

namespace shearlab {

using nlohmann::json;

json profilesJson(const GapProfileSeries& series, double fromStrain, double toStrain) {
  const GapProfile avg = series.average(fromStrain, toStrain);
  auto column = [&](double GapProfileBin::*field) {
    json a = json::array();
    for (const GapProfileBin& b : avg.bins) {
      const double v = b.*field;
      a.push_back(std::isfinite(v) ? json(v) : json(nullptr));
    }
    return a;
  };
  json j = json::object();
  j["bin_width"] = 1;
  j["y"] = column(&GapProfileBin::y);
  j["vx"] = column(&GapProfileBin::vx);
  j["vx_affine"] = column(&GapProfileBin::vxAffine);
  j["phi"] = column(&GapProfileBin::phi);
  j["sigma_xy"] = column(&GapProfileBin::sigmaXY);
  j["sigma_yy"] = column(&GapProfileBin::sigmaYY);
  j["sigma_xy_drag"] = column(&GapProfileBin::dragXY);
  j["sigma_yy_drag"] = column(&GapProfileBin::dragYY);
  j["samples"] = avg.samples;
  j["from_strain"] = fromStrain;
  j["to_strain"] = toStrain;
  return j;
}

}  // namespace shearlab
