// Bounded, deterministic fuzzing of the two readers of untrusted bytes: the preset parser and
// the checkpoint reader. Inputs are mutations of valid files (bit flips, truncations,
// insertions, deletions, random JSON values per field, random --set assignments). Every input
// must be either accepted as a fully valid scene or refused with the reader's own error type
// and a message naming the file, the field or the position; a crash, a foreign exception or
// a silently changed value fails. The counts are printed (docs/reliability.md quotes them).
#include <gtest/gtest.h>

#include <cfloat>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "cli_support.h"
#include "engine/io/checkpoint.h"
#include "engine/io/preset.h"
#include "engine/physics/prepare.h"
#include "engine/physics/rng.h"
#include "engine/run/guards.h"
#include "engine/run/sweep_plan.h"
#include "engine/scene/scene_schema.h"
#include "engine/version.h"
#include "test_support.h"

namespace shearlab {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::string kSource = SHEARLAB_SOURCE_DIR;

std::vector<std::string> validPresets() {
  std::vector<std::string> texts;
  for (const auto& entry : fs::directory_iterator(kSource + "/presets"))
    if (entry.path().extension() == ".json" && !isSweepFile(entry.path().string()))
      texts.push_back(cli::slurp(entry.path().string()));  // a sweep file is not a scene
  std::sort(texts.begin(), texts.end());  // directory order is not deterministic
  return texts;
}

// Printable form of arbitrary bytes for failure messages.
std::string escaped(const std::string& bytes) {
  std::string out;
  for (unsigned char c : bytes) {
    if (c >= 32 && c < 127) {
      out += static_cast<char>(c);
    } else {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    }
  }
  return out;
}

// ---- byte-level mutations ------------------------------------------------------------------

const std::vector<std::string> kTokens = {
    "{",   "}",    "[",     "]",    "\"",       ",",       ":",  "-",    "1e999", "-1e999",
    "NaN", "null", "true",  "0",    "1e-400",   "\\u0000", "\\", "\xff", "\xc3",  "\xe2\x82",
    " ",   "\n",   "\"N\"", "0.0e", "\"mu_p\"", "//",      "/*", "1.",   "+1",    "0x10"};

std::string mutateBytes(std::string s, Rng& rng) {
  const int kind = static_cast<int>(rng.below(5));
  const size_t at = s.empty() ? 0 : rng.below(s.size() + 1);
  switch (kind) {
    case 0:  // flip bits
      for (int k = 0, n = 1 + static_cast<int>(rng.below(4)); k < n && !s.empty(); ++k)
        s[rng.below(s.size())] ^= static_cast<char>(1u << rng.below(8));
      break;
    case 1:  // truncate
      s.resize(at);
      break;
    case 2:  // insert a token
      s.insert(at, kTokens[rng.below(kTokens.size())]);
      break;
    case 3:  // insert random bytes
      for (int k = 0, n = 1 + static_cast<int>(rng.below(8)); k < n; ++k)
        s.insert(s.begin() + static_cast<std::ptrdiff_t>(std::min(at, s.size())),
                 static_cast<char>(rng.below(256)));
      break;
    default:  // delete a range
      s.erase(std::min(at, s.size()), rng.below(16));
      break;
  }
  return s;
}

// ---- random JSON values --------------------------------------------------------------------

json randomValue(Rng& rng, const FieldSpec* f, int depth = 0) {
  switch (rng.below(depth < 2 ? 12 : 10)) {
    case 0:
      return nullptr;
    case 1:
      return rng.below(2) == 1;
    case 2:
      return static_cast<int64_t>(rng.below(11)) - 5;
    case 3: {
      const json big[] = {2147483648LL, 9007199254740992LL, 9007199254740993LL,
                          INT64_MAX,    INT64_MIN,          UINT64_MAX};
      return big[rng.below(6)];
    }
    case 4:
      return rng.uniform(-2, 2);
    case 5: {
      const double extreme[] = {1e-308, 5e-324, 1e308, -1e308, DBL_MAX, -0.0, 1e-300, 1e300};
      return extreme[rng.below(8)];
    }
    case 6: {  // on and just beyond the edges of the allowed range
      if (!f || (f->type != FieldType::Number && f->type != FieldType::Integer)) return 1;
      const double span = std::max(1e-300, std::abs(f->max - f->min));
      const double edge[] = {f->min,
                             f->max,
                             f->min - 1e-9 * span,
                             f->max + 1e-9 * span,
                             std::nextafter(f->min, -DBL_MAX),
                             std::nextafter(f->max, DBL_MAX)};
      return edge[rng.below(6)];
    }
    case 7: {
      std::string s;
      for (int k = 0, n = static_cast<int>(rng.below(12)); k < n; ++k)
        s += static_cast<char>(32 + rng.below(95));
      return s;
    }
    case 8:
      if (f && !f->choices.empty()) return f->choices[rng.below(f->choices.size())];
      return "uniform";
    case 9:
      return "0.5";
    case 10: {
      json a = json::array();
      for (int k = 0, n = static_cast<int>(rng.below(3)); k < n; ++k)
        a.push_back(randomValue(rng, f, depth + 1));
      return a;
    }
    default:
      return json{{"value", randomValue(rng, f, depth + 1)}};
  }
}

// A refusal must say where: a known field in quotes, or the JSON position, or the shape.
bool namesTheProblem(const std::string& m) {
  if (m.find("not valid JSON") != std::string::npos)
    return m.find("line ") != std::string::npos && m.find("column ") != std::string::npos;
  if (m.find("must be a JSON object") != std::string::npos) return true;
  if (m.find("not a usable JSON number") != std::string::npos) return true;
  if (m.find("unknown field '") != std::string::npos) return true;
  for (const auto& f : sceneFields())
    if (m.find("'" + f.name + "'") != std::string::npos) return true;
  return false;
}

// An accepted scene must be valid as a whole: its resolved JSON reads back to the same
// scene, it can be built, and every number sits in its field's range.
void expectFullyValid(const Scene& s, const std::string& input) {
  json j = sceneToJson(s);
  j.erase("name");
  Scene again;
  ASSERT_NO_THROW(again = sceneFromJson(j, "roundtrip")) << escaped(input);
  EXPECT_EQ(sceneHash(again), sceneHash(s)) << escaped(input);
  EXPECT_NO_THROW(checkBuildable(s)) << escaped(input);
  EXPECT_TRUE(checkSceneConsistency(s).empty()) << escaped(input);
}

// The value of a JSON number without rounding (long double holds any int64 or uint64).
long double exactly(const json& v) {
  if (v.is_number_unsigned()) return static_cast<long double>(v.get<uint64_t>());
  if (v.is_number_integer()) return static_cast<long double>(v.get<int64_t>());
  return static_cast<long double>(v.get<double>());
}

struct Tally {
  size_t tried = 0, accepted = 0, refused = 0;
  void print(const char* what) const {
    std::printf("fuzz %s: %zu inputs (%zu accepted, %zu refused)\n", what, tried, accepted,
                refused);
  }
};

// Thousands of small files: on tmpfs when there is one (a disk makes this I/O bound).
std::string fuzzDir(const std::string& name) {
  const fs::path shm = "/dev/shm";
  std::error_code ec;
  if (fs::is_directory(shm, ec) && ::access(shm.c_str(), W_OK) == 0) {
    const fs::path dir = shm / ("shearlab_fuzz_" + std::to_string(getpid())) / name;
    fs::remove_all(dir, ec);
    if (fs::create_directories(dir, ec)) return dir.string();
  }
  return cli::scratchDir(name);
}

TEST(Fuzz, PresetParserSurvivesByteMutations) {
  const auto seeds = validPresets();
  ASSERT_GE(seeds.size(), 4u);
  const std::string path = fuzzDir("bytes") + "/mutant.json";
  Rng rng(20260101);
  Tally t;
  for (int k = 0; k < 20000; ++k) {
    std::string text = seeds[rng.below(seeds.size())];
    for (int m = 0, n = 1 + static_cast<int>(rng.below(3)); m < n; ++m)
      text = mutateBytes(text, rng);
    cli::writeFile(path, text);
    ++t.tried;
    try {
      const Scene s = loadPreset(path);
      ++t.accepted;
      expectFullyValid(s, text);
    } catch (const PresetError& e) {
      ++t.refused;
      const std::string m = e.what();
      EXPECT_EQ(m.rfind(path + ":", 0), 0u) << "names the file: " << m;
      EXPECT_TRUE(namesTheProblem(m)) << m << "\ninput: " << escaped(text);
    } catch (const std::exception& e) {
      ADD_FAILURE() << "foreign exception " << e.what() << "\ninput: " << escaped(text);
    }
    if (::testing::Test::HasFailure()) break;  // one clear report, not thousands
  }
  t.print("preset bytes");
  EXPECT_GT(t.refused, t.tried / 2);
  EXPECT_GT(t.accepted, 100u) << "mutations that keep a valid preset must be accepted";
}

TEST(Fuzz, PresetParserChecksEveryFieldValue) {
  const auto seeds = validPresets();
  Rng rng(20260102);
  Tally t;
  size_t built = 0;
  for (int k = 0; k < 8000; ++k) {
    json j = json::parse(seeds[rng.below(seeds.size())]);
    std::vector<std::pair<const FieldSpec*, json>> assigned;
    for (int m = 0, n = 1 + static_cast<int>(rng.below(3)); m < n; ++m) {
      const FieldSpec* f =
          rng.below(10) == 0 ? nullptr : &sceneFields()[rng.below(sceneFields().size())];
      const std::string key = f ? f->name : "field_" + std::to_string(rng.below(5));
      const json v = randomValue(rng, f);
      j[key] = v;
      assigned.emplace_back(f, v);
    }
    const std::string input = j.dump();
    ++t.tried;
    try {
      const Scene s = sceneFromJson(j, "fuzz.json");
      ++t.accepted;
      expectFullyValid(s, input);
      for (const auto& [f, v] : assigned) {  // nothing coerced or silently changed
        if (!f || !j.contains(f->name) || j[f->name] != v) continue;  // overwritten later
        if (f->type == FieldType::Number || f->type == FieldType::Integer)
          EXPECT_EQ(static_cast<long double>(f->getNumber(s)), exactly(v))
              << f->name << " in " << input;
        else if (f->type == FieldType::Boolean)
          EXPECT_EQ(f->getNumber(s) != 0, v.get<bool>()) << f->name << " in " << input;
        else
          EXPECT_EQ(f->getText(s), v.get<std::string>()) << f->name << " in " << input;
      }
      // A scene that passes validation builds and steps (kept small to stay fast).
      if (s.N <= 600 && built < 200) {
        Simulation sim(s);
        sim.advance(20);
        EXPECT_FALSE(checkStep(sim)) << input;
        ++built;
      }
    } catch (const PresetError& e) {
      ++t.refused;
      const std::string m = e.what();
      EXPECT_EQ(m.rfind("fuzz.json: ", 0), 0u) << m;
      EXPECT_TRUE(namesTheProblem(m)) << m << "\ninput: " << input;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "foreign exception " << e.what() << "\ninput: " << input;
    }
    if (::testing::Test::HasFailure()) break;
  }
  t.print("preset field values");
  std::printf("fuzz preset field values: %zu accepted scenes built and stepped\n", built);
  EXPECT_GT(t.accepted, 100u);
  EXPECT_GT(t.refused, 4000u);
  EXPECT_GT(built, 20u);
}

TEST(Fuzz, OverridesAreValidatedLikeTheFile) {
  const Scene base = loadPreset(kSource + "/presets/demo.json");
  Rng rng(20260103);
  const std::vector<std::string> words = {
      "",       "nan",      "inf", "-inf",      "1e400", "-",    "\"unterminated", "\xff\xfe",
      "0x10",   "1,2",      "[1]", "{\"a\":1}", "null",  "true", "direct",         "\"direct\"",
      "1e-320", "\xc3\x28", "=",   "2=3",       " 1",    "1 ",   "1e19",           "-0"};
  Tally t;
  for (int k = 0; k < 8000; ++k) {
    const FieldSpec* f = &sceneFields()[rng.below(sceneFields().size())];
    std::string key = rng.below(8) == 0 ? "mu" : f->name;
    std::string value = rng.below(2) ? words[rng.below(words.size())] : randomValue(rng, f).dump();
    if (rng.below(6) == 0) value = mutateBytes(value, rng);
    std::string assignment = rng.below(20) == 0 ? value : key + "=" + value;
    std::replace(assignment.begin(), assignment.end(), '\0', '\1');  // argv cannot hold NUL
    Scene s = base;
    ++t.tried;
    try {
      applyOverride(s, assignment);
      ++t.accepted;
      expectFullyValid(s, assignment);
      EXPECT_EQ(s.name, base.name);
    } catch (const PresetError& e) {
      ++t.refused;
      const std::string m = e.what();
      EXPECT_EQ(m.rfind("--set " + assignment, 0), 0u) << m;
      EXPECT_EQ(sceneHash(s), sceneHash(base)) << "a refused override must not change the scene";
    } catch (const std::exception& e) {
      ADD_FAILURE() << "foreign exception " << e.what() << "\ninput: " << escaped(assignment);
    }
    if (::testing::Test::HasFailure()) break;
  }
  t.print("--set assignments");
  EXPECT_GT(t.accepted, 300u);
  EXPECT_GT(t.refused, 4000u);
}

// ---- targeted bad input -------------------------------------------------------------------

std::string refusal(const json& j) {
  try {
    sceneFromJson(j, "bad.json");
  } catch (const PresetError& e) {
    return e.what();
  }
  return "";
}

std::string overrideRefusal(const std::string& assignment) {
  Scene s = loadPreset(kSource + "/presets/demo.json");
  try {
    applyOverride(s, assignment);
  } catch (const PresetError& e) {
    return e.what();
  }
  return "";
}

TEST(BadInput, EveryBoundedFieldRefusesValuesJustOutsideItsRange) {
  // Zero, negative, or just beyond the maximum: each refused with the field and its range.
  size_t tried = 0;
  for (const FieldSpec& f : sceneFields()) {
    if (f.type != FieldType::Number && f.type != FieldType::Integer) continue;
    const double step = f.type == FieldType::Integer ? 1.0 : 0.0;
    const double below =
        f.minExclusive ? f.min : (step > 0 ? f.min - step : std::nextafter(f.min, -DBL_MAX));
    const double above = step > 0 ? f.max + step : std::nextafter(f.max, DBL_MAX);
    for (double v : {below, above, -1.0, 0.0}) {
      const bool allowed = (f.minExclusive ? v > f.min : v >= f.min) && v <= f.max;
      if (allowed) continue;  // e.g. 0 where 0 is fine
      const std::string m = refusal(json{{f.name, v}});
      ++tried;
      EXPECT_NE(m.find("field '" + f.name + "' must be " + f.rangeText()), std::string::npos)
          << f.name << " = " << v << ": " << m;
    }
  }
  std::printf("bad input: %zu out-of-range values over the schema, all refused\n", tried);
  EXPECT_GT(tried, 60u);
}

TEST(BadInput, StepAndSampleCountsThatCannotBeCountedAreRefused) {
  // Each field is in range, but together they ask for more steps than an int64 step counter
  // (exact as a double) can count: before, the count overflowed and such a run ended after
  // 200 steps while claiming its full strain.
  for (const json& j : {json{{"J", 1e-300}}, json{{"dt_factor", 1e-300}},
                        json{{"J", 1e-6}, {"Delta", 1e-6}, {"dt_factor", 1e-3}, {"strain", 1e6}}}) {
    const std::string m = refusal(j);
    EXPECT_NE(m.find("fields 'strain', 'J', 'Delta' and 'dt_factor' give"), std::string::npos)
        << j.dump() << ": " << m;
    EXPECT_NE(m.find("at most 2^53"), std::string::npos) << m;
  }
  const std::string m =
      refusal(json{{"sample_every", 1e-300}, {"transient_block", 1e-300}, {"error_block", 1e-300}});
  EXPECT_NE(m.find("fields 'strain' and 'sample_every' ask for"), std::string::npos) << m;
  EXPECT_EQ(refusal(json{{"J", 1e-6}, {"strain", 10}}), "") << "slow but countable is fine";
}

TEST(BadInput, IntegersBeyondTwoToThe53AreRefusedNotRounded) {
  // 2^53 + 1 rounds to 2^53 (the maximum) on its way to a double.
  const std::string m = refusal(json::parse(R"({"seed": 9007199254740993})"));
  EXPECT_NE(m.find("field 'seed' must be an integer in"), std::string::npos) << m;
  EXPECT_NE(m.find("got 9007199254740993"), std::string::npos) << m;
  EXPECT_EQ(refusal(json::parse(R"({"seed": 9007199254740992})")), "");
  EXPECT_NE(refusal(json::parse(R"({"N": 18446744073709551615})")).find("field 'N'"),
            std::string::npos);
}

TEST(BadInput, NaNAndInfinityNeverReachAScene) {
  const std::string path = cli::scratchDir("nan") + "/nan.json";
  cli::writeFile(path, "{\"N\": 200,\n \"J\": NaN}");
  std::string m;
  try {
    loadPreset(path);
  } catch (const PresetError& e) {
    m = e.what();
  }
  EXPECT_NE(m.find("not valid JSON"), std::string::npos) << m;
  EXPECT_NE(m.find("line 2, column"), std::string::npos) << m;
  for (const char* v : {"nan", "NaN", "inf", "-inf", "Infinity"})
    EXPECT_NE(overrideRefusal(std::string("J=") + v).find("field 'J' must be a number in (0, 10]"),
              std::string::npos)
        << v;
  EXPECT_NE(overrideRefusal("J=1e400").find("not a usable number"), std::string::npos);
  EXPECT_NE(overrideRefusal("mu_p=-1e400").find("not a usable number"), std::string::npos);
}

TEST(BadInput, BrokenUtf8IsRefusedBeforeItReachesALogOrCheckpoint) {
  // Logs and checkpoints hold the scene as JSON, which cannot carry broken UTF-8: before, such
  // a description passed validation and the run died (exit 1) after creating its folder.
  const std::string m = overrideRefusal("description=caf\xe9");
  EXPECT_NE(m.find("field 'description' must be valid UTF-8 text"), std::string::npos) << m;
  EXPECT_NE(overrideRefusal("mu_p=\xff").find("field 'mu_p' must be a number"), std::string::npos)
      << "a PresetError naming the field, not a JSON library exception";
  // A preset whose file name is not UTF-8 still gives a scene name JSON can hold.
  const std::string dir = cli::scratchDir("utf8");
  const std::string odd = dir + "/caf\xe9.json";
  cli::writeFile(odd, R"({"N": 200})");
  const Scene s = loadPreset(odd);
  EXPECT_NO_THROW((void)sceneToJson(s).dump());
  // End to end: refused before any work, nothing written.
  const cli::Result r = cli::run({"run", kSource + "/presets/demo.json", "--out", dir + "/out",
                                  "--set", "description=\xff\xfe"});
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_FALSE(fs::exists(dir + "/out"));
}

// ---- checkpoints ---------------------------------------------------------------------------

struct ValidCheckpoint {
  Scene scene;
  std::string bytes;
};

ValidCheckpoint validCheckpoint(const std::string& path) {
  ValidCheckpoint v;
  v.scene = testing::quickScene(60, 0.5, 0.05, 0.5);
  v.scene.Lx = 7;
  Simulation sim(v.scene);
  sim.finishPreparation();
  sim.advance(300);  // shear, with contacts, springs and a sample
  CheckpointHeader h{kVersion, sceneHash(v.scene), sceneToJson(v.scene).dump(), 1234, 5.0};
  writeCheckpoint(path, h, sim);
  v.bytes = cli::slurp(path);
  return v;
}

TEST(Fuzz, CheckpointReaderRejectsEveryMutatedFile) {
  const std::string dir = fuzzDir("checkpoint");
  const ValidCheckpoint valid = validCheckpoint(dir + "/valid.bin");
  ASSERT_NO_THROW(readCheckpoint(dir + "/valid.bin"));
  const std::string path = dir + "/mutant.bin";
  Rng rng(20260104);
  Tally t;
  for (int k = 0; k < 4000; ++k) {
    std::string bytes = valid.bytes;
    const int kind = static_cast<int>(rng.below(4));
    if (kind == 0) {  // bit flips anywhere, the checksum included
      for (int m = 0, n = 1 + static_cast<int>(rng.below(8)); m < n; ++m)
        bytes[rng.below(bytes.size())] ^= static_cast<char>(1u << rng.below(8));
    } else if (kind == 1) {  // truncation, half of them near either end
      const size_t cut = rng.below(3) == 0   ? rng.below(64)
                         : rng.below(2) == 0 ? bytes.size() - 1 - rng.below(64)
                                             : rng.below(bytes.size());
      bytes.resize(cut);
    } else if (kind == 2) {  // insertion
      const size_t at = rng.below(bytes.size() + 1);
      for (int m = 0, n = 1 + static_cast<int>(rng.below(16)); m < n; ++m)
        bytes.insert(bytes.begin() + static_cast<std::ptrdiff_t>(at),
                     static_cast<char>(rng.below(256)));
    } else {  // deletion
      bytes.erase(rng.below(bytes.size()), 1 + rng.below(16));
    }
    if (bytes == valid.bytes) continue;  // a flip pair that cancelled out
    cli::writeFile(path, bytes);
    ++t.tried;
    try {
      readCheckpoint(path);
      ADD_FAILURE() << "accepted a damaged checkpoint (mutation " << kind << ")";
    } catch (const CheckpointError& e) {
      ++t.refused;
      const std::string m = e.what();
      EXPECT_NE(m.find(path), std::string::npos) << m;
      EXPECT_TRUE(m.find("corrupt") != std::string::npos ||
                  m.find("truncated") != std::string::npos ||
                  m.find("not a shearlab checkpoint") != std::string::npos)
          << m;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "foreign exception " << e.what();
    }
    if (::testing::Test::HasFailure()) break;
  }
  t.print("checkpoint files");
  EXPECT_EQ(t.refused, t.tried) << "the checksum must catch every damaged file";
}

TEST(Fuzz, StateLoaderRefusesInconsistentPayloads) {
  // Past the checksum (a payload damaged before it was summed, or crafted): the loader must
  // throw CheckpointError or yield a state whose arrays the guards can scan safely.
  const std::string dir = cli::scratchDir("fuzz_payload");
  const ValidCheckpoint valid = validCheckpoint(dir + "/valid.bin");
  const CheckpointFile file = readCheckpoint(dir + "/valid.bin");
  Rng rng(20260105);
  Tally t;
  for (int k = 0; k < 4000; ++k) {
    std::vector<char> payload = file.payload;
    const int kind = static_cast<int>(rng.below(3));
    if (kind == 0) {
      for (int m = 0, n = 1 + static_cast<int>(rng.below(4)); m < n; ++m)
        payload[rng.below(payload.size())] ^= static_cast<char>(1u << rng.below(8));
    } else if (kind == 1) {
      payload.resize(rng.below(payload.size()));
    } else {  // overwrite 8 bytes (a length, an index, a double) with something extreme
      const uint64_t extreme[] = {0, 1, UINT64_MAX, 1ULL << 40, 0x7ff8000000000000ULL};
      const uint64_t v = extreme[rng.below(5)];
      const size_t at = rng.below(payload.size() - 8);
      std::memcpy(payload.data() + at, &v, sizeof v);
    }
    ++t.tried;
    try {
      BinaryReader in(payload.data(), payload.size());
      auto sim = Simulation::restore(valid.scene, in, 1);
      ++t.accepted;
      (void)checkState(*sim);  // must not read out of bounds (ASan build)
      (void)sim->snapshot();
    } catch (const CheckpointError&) {
      ++t.refused;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "foreign exception " << e.what();
    }
    if (::testing::Test::HasFailure()) break;
  }
  t.print("checkpoint payloads");
  EXPECT_GT(t.refused, t.tried / 4);
}

}  // namespace
}  // namespace shearlab
