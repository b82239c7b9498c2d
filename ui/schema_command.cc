#include "schema_command.h"

#include <cstdio>
#include <sstream>

#include "cli_args.h"
#include "engine/scene/scene_schema.h"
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

namespace {

int printSchema(bool markdown) {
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

}  // namespace

int schemaCommand(const std::vector<std::string>& args) {
  bool markdown = false;
  ArgParser parser("schema", "shearlab schema [--markdown]",
                   "Lists every preset field with its unit, default and allowed range.");
  parser.flag("--markdown", "as the Markdown table of docs/presets.md", &markdown);
  return runParsed(parser, args, [&] { return printSchema(markdown); });
}

}  // namespace shearlab
