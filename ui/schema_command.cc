#include "schema_command.h"

#include <cstdio>
#include <sstream>

#include "engine/scene_schema.h"
#include "run_command.h"

namespace shearlab {

std::string schemaMarkdown() {
  std::ostringstream m;
  m << "| field | meaning | unit | default | allowed |\n|---|---|---|---|---|\n";
  for (const auto& f : sceneFields()) {
    std::string allowed = f.rangeText();
    m << "| `" << f.name << "` | " << f.description << " | " << (f.unit.empty() ? "-" : f.unit)
      << " | `" << f.defaultText() << "` | " << allowed << " |\n";
  }
  return m.str();
}

int schemaCommand(const std::vector<std::string>& args) {
  const bool markdown = !args.empty() && args[0] == "--markdown";
  if (!args.empty() && !markdown) {
    std::fprintf(stderr, "usage: shearlab schema [--markdown]\n");
    return kExitBadInput;
  }
  if (markdown) {
    std::fputs(schemaMarkdown().c_str(), stdout);
    return 0;
  }
  for (const auto& f : sceneFields())
    std::printf("%-22s %-8s default %-14s %s\n    %s\n", f.name.c_str(),
                f.unit.empty() ? "-" : f.unit.c_str(), f.defaultText().c_str(),
                f.rangeText().c_str(), f.description.c_str());
  return 0;
}

}  // namespace shearlab
