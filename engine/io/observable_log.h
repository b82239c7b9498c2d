// observables.jsonl: a header line (scene, resolved parameters, version, scene hash, units)
// then one JSON object per sample, each line flushed as it is written, so a log is valid line
// by line whenever a run stops.
#pragma once
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "../observables.h"

namespace shearlab {

nlohmann::json sampleToJson(const Sample& s);
Sample sampleFromJson(const nlohmann::json& j);
// Units and meaning of every logged observable.
nlohmann::json observableDescriptions();

class ObservableLog {
 public:
  // Starts a new log (truncating) with `header` as its first line.
  static ObservableLog create(const std::string& path, const nlohmann::json& header);
  // Reopens a log, keeping exactly its first `bytes` bytes (what a checkpoint covered).
  static ObservableLog resume(const std::string& path, int64_t bytes);
  ObservableLog(ObservableLog&& o) noexcept;
  ObservableLog& operator=(ObservableLog&&) = delete;
  ~ObservableLog();

  void write(const Sample& s);
  int64_t bytes() const { return bytes_; }
  const std::string& path() const { return path_; }

 private:
  ObservableLog(std::string path, std::FILE* f, int64_t bytes)
      : path_(std::move(path)), f_(f), bytes_(bytes) {}
  void writeLine(const std::string& line);
  std::string path_;
  std::FILE* f_ = nullptr;
  int64_t bytes_ = 0;
};

// Reads a log back: header and samples. Throws std::runtime_error naming the bad line.
struct LogContents {
  nlohmann::json header;
  std::vector<Sample> samples;
};
LogContents readObservableLog(const std::string& path);

}  // namespace shearlab
