#include "replay_command.h"

#include <cstdio>

#include "cli_args.h"
#include "engine/run/replay.h"
#include "run_command.h"

namespace shearlab {

int replayCommand(const std::vector<std::string>& args) {
  std::string source, out;
  bool force = false;
  int threads = 0;
  ArgParser parser("replay", "shearlab replay RUN_DIR [--out DIR] [--force] [--threads N]",
                   "run RUN_DIR's scene again headless with the edits its log records (from the "
                   "window or a script) and check that every sample comes out the same");
  parser.positional("RUN_DIR", "the run to replay", &source)
      .option("--out", "DIR", "where the replay writes (default RUN_DIR-replay)", &out, "-o")
      .option("--threads", "N", "threads (default: as the system size makes worthwhile)",
              [&](const std::string& v) { threads = parseInteger("--threads", v, 1, 256); })
      .flag("--force", "overwrite --out if it holds a run", &force);
  return runParsed(parser, args, [&] {
    RunStart start;
    start.folder = out.empty() ? source + "-replay" : out;
    start.force = force;
    start.threads = threads;
    try {
      const ReplayReport r = replayRun(source, start);
      if (r.difference) {
        std::fprintf(stderr, "shearlab replay: %s: %s\n", r.folder.c_str(), r.difference->c_str());
        return int(kExitFailure);
      }
      std::printf("shearlab replay: %s reproduces %s: %zu samples and %zu edits identical\n",
                  r.folder.c_str(), source.c_str(), r.samples, r.edits);
      return int(kExitOk);
    } catch (const RunInputError& e) {
      std::fprintf(stderr, "shearlab replay: %s\n", e.what());
      return int(kExitBadInput);
    }
  });
}

}  // namespace shearlab
