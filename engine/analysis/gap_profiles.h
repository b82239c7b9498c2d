// Profiles across the gap (issue 7 item 4): mean velocity, packing fraction and contact stress
// in bins of width 1 D measured from y_b, so that wall slip and shear bands show. One profile
// per sample; GapProfileSeries keeps them with their strains and averages a window.
#pragma once
#include <cstdint>
#include <type_traits>
#include <vector>

#include "engine/io/binary_io.h"
#include "engine/physics/observables.h"

namespace shearlab {

// Bin k covers [y_b + k, y_b + k + 1); its plane is the horizontal line through its centre.
struct GapProfileBin {
  double y = 0;         // bin centre relative to y_b
  double vx = 0;        // mean V_x of free disks centred in the bin; NaN when there are none
  double vxAffine = 0;  // gamma_dot y, the affine value at the centre
  double phi = 0;       // free-disk area in the bin / bin area (L_x * 1)
  // Contact stress on the bin's plane: the force on the grains above it from those below,
  // per length, signed like the sample's wall stresses (sigma = -F_x, p = +F_y of the grains
  // on the top wall), so a plane just under the top wall, with no free disk above it, reads
  // sigma and p. Planes inside a wall's strip of grains read only the wall-free contacts
  // that cross them (wall grains have no contacts among themselves).
  double sigmaXY = 0, sigmaYY = 0;
  // Drag of the free disks above the plane per length, -F^v_x / L_x and +F^v_y / L_x, signed
  // so that contact + drag = the top wall's sigma and p (the grains above the plane are in
  // force balance): exact at every step for planes between the walls' grains.
  double dragXY = 0, dragYY = 0;
  double disks = 0;    // free disks centred in the bin (an average: mean per sample)
  double samples = 1;  // samples that have this bin (1 for one sample)
};
static_assert(std::is_trivially_copyable_v<GapProfileBin>, "bins are saved as plain bytes");

struct GapProfile {
  std::vector<GapProfileBin> bins;  // ceil(H) bins for one sample
  size_t samples = 0;               // samples behind it: 1 for one, the window's for an average
};

// The profile of one sample, from the same inputs as measureSample: velocities and contact
// forces of the last step, positions taken back to that step (y - v_y dt). kt is the
// tangential stiffness of the contact law (f_T = -k_t xi when in.friction).
//
// sigmaXY, sigmaYY are the contact part alone. Force balance of the grains above a plane says
// contact stress + drag term = the top wall's stress, so the contact part is the plane's
// whole stress only in a steady state where the mean drag above the plane vanishes (mean
// V_y = 0 for sigma_yy; for sigma_xy a mean V_x equal to the affine one over the grains
// above). It need not: at N = 200, J = 0.01, mu_p = 0.5 the drag term is ~1/3 of sigma at
// mid-gap, so the drag terms are kept beside the contact part.
GapProfile measureGapProfile(const SampleInputs& in, double kt);

class GapProfileSeries {
 public:
  void append(double strain, GapProfile profile);
  size_t size() const { return profiles_.size(); }
  const std::vector<double>& strains() const { return strains_; }
  const std::vector<GapProfile>& profiles() const { return profiles_; }

  // Bin-by-bin mean over the samples with fromStrain < strain <= toStrain (the samples that
  // estimateWindow uses: a sample closes the interval ending at its strain). H fluctuates, so
  // the last bin is missing from some samples: each bin averages the samples that have it.
  // vx is weighted by the disks in the bin; the other fields are plain sample means.
  GapProfile average(double fromStrain, double toStrain) const;

  void save(BinaryWriter& out) const;
  void load(BinaryReader& in);  // replaces the contents; throws CheckpointError

 private:
  std::vector<double> strains_;
  std::vector<GapProfile> profiles_;
};

}  // namespace shearlab
