// Factories of the built-in colour modes (registered by color_mode_registry.cc).
#pragma once
#include <functional>
#include <memory>
#include <string>

#include "color_mode.h"
#include "rolling_clusters.h"

namespace shearlab {

std::unique_ptr<ColorMode> makeContactsMode();
std::unique_ptr<ColorMode> makeNonaffineMode();
std::unique_ptr<ColorMode> makeRotationMode();
std::unique_ptr<ColorMode> makePlainMode();
// Pebble-game rigid clusters (engine/analysis/rigidity.h), sliding and overconstrained contacts.
std::unique_ptr<ColorMode> makeRigidityMode();

// Colours disks by the clusters `labeler` finds; `title` and `notes` say what they are.
using ClusterLabeler = std::function<ClusterLabels(const Snapshot&)>;
std::unique_ptr<ColorMode> makeClustersMode(std::string name, ClusterLabeler labeler,
                                            std::string title, std::vector<std::string> notes);
// Rolling-contact clusters: the cheap every-frame view (rigidity is the pebble game).
std::unique_ptr<ColorMode> makeRollingClustersMode();

}  // namespace shearlab
