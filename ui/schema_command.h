#pragma once
#include <string>
#include <vector>

namespace shearlab {
// `shearlab schema [--markdown]`: the preset fields (docs/presets.md is generated from this).
int schemaCommand(const std::vector<std::string>& args);
std::string schemaMarkdown();
}  // namespace shearlab
