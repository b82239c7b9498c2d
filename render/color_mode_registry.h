// Colour modes by name. The built-in ones (contacts, nonaffine, rotation, clusters, plain) are
// registered on first use; registering an existing name replaces it (e.g. "clusters" once
// pebble-game rigid clusters exist). Thread-safe.
#pragma once
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "color_mode.h"

namespace shearlab {

using ColorModeFactory = std::function<std::unique_ptr<ColorMode>()>;

void registerColorMode(const std::string& name, const std::string& summary,
                       ColorModeFactory factory);
// nullptr when no mode has this name.
std::unique_ptr<ColorMode> makeColorMode(const std::string& name);
// In registration order.
std::vector<std::string> colorModeNames();
// "contacts: sliding vs rolling contacts, width ~ fn\n..." for usage texts.
std::string colorModeHelp();

}  // namespace shearlab
