// observables.jsonl: a header line (scene, resolved parameters, version, scene hash, units)
// then one JSON object per sample. Every line starts with "type": "header" or "sample" (later
// also "event", "warning"), so pandas.read_json(lines=True) can tell them apart; sample keys
// come in Sample::fields() order (docs/outputs.md). Each line goes to the file in one write; a
// write that fails (full disk) is cut back off, so the log is valid line by line whenever a run
// stops.
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "engine/physics/observables.h"

namespace shearlab {

// {"type": "sample", "step": ..., then every field of Sample::fields() in that order}.
nlohmann::ordered_json sampleToJson(const Sample& s);
// The header as its log line: "type": "header" first, then `header`'s keys.
nlohmann::ordered_json headerLine(const nlohmann::json& header);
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
  // A line that is not a sample (a parameter edit, ...): written as given; it carries
  // "type": "event" first so readers keep it apart from the samples, then its keys in order.
  void writeEvent(const nlohmann::ordered_json& event);
  int64_t bytes() const { return bytes_; }
  const std::string& path() const { return path_; }

 private:
  ObservableLog(std::string path, int fd, int64_t bytes)
      : path_(std::move(path)), fd_(fd), bytes_(bytes) {}
  void writeLine(const std::string& line);
  std::string path_;
  int fd_ = -1;
  int64_t bytes_ = 0;
};

// Reads a log back: header and samples (the layout with "type" and the older one without). Throws
// std::runtime_error naming the bad line.
struct LogContents {
  nlohmann::json header;
  std::vector<Sample> samples;
  std::vector<nlohmann::json> events;  // lines with "type": "event", in order
};
LogContents readObservableLog(const std::string& path);
// Just the header line (the rest may be cut short by a crash or a full disk).
nlohmann::json readObservableLogHeader(const std::string& path);

}  // namespace shearlab
