#include "fonts.h"

#include <imgui.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <vector>

#ifndef SHEARLAB_DEFAULT_FONT
#define SHEARLAB_DEFAULT_FONT "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf"
#endif

namespace shearlab {
namespace {

// The characters frames, plots and the window write (0-terminated pairs, as ImGui wants).
const ImWchar kGlyphRanges[] = {
    0x0020, 0x00FF,  // Basic Latin, Latin-1 (±, ×, ·, °)
    0x0300, 0x036F,  // combining marks: the dot of γ̇
    0x0370, 0x03FF,  // Greek
    0x2000, 0x206F,  // punctuation: dashes, ′, …
    0x2070, 0x209F,  // super- and subscripts
    0x2190, 0x21FF,  // arrows
    0x2200, 0x22FF,  // mathematical operators: ≈, ∝, ≤, ≥, −
    0,
};

struct Symbol {
  const char* name;
  const char* unicode;  // UTF-8
  const char* ascii;
};

// The one table of how a symbol is written. gamma_dot is γ followed by U+0307 COMBINING DOT
// ABOVE, which DejaVu Sans draws over the γ (zero advance).
const Symbol kSymbols[] = {
    {"mu", "\u03BC", "mu"},
    {"phi", "\u03C6", "phi"},
    {"chi", "\u03C7", "chi"},
    {"gamma", "\u03B3", "gamma"},
    {"gamma_dot", "\u03B3\u0307", "gamma_dot"},
    {"Delta", "\u0394", "Delta"},
    {"omega", "\u03C9", "omega"},
    {"Omega", "\u03A9", "Omega"},
    {"eta", "\u03B7", "eta"},
    {"sigma", "\u03C3", "sigma"},
    {"theta", "\u03B8", "theta"},
    {"approx", "\u2248", "~"},
    {"pm", "\u00B1", "+-"},
    {"propto", "\u221D", "~"},
    {"times", "\u00D7", "x"},
    {"le", "\u2264", "<="},
    {"ge", "\u2265", ">="},
};

std::vector<char> readFile(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return {};
  return std::vector<char>(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

// TrueType (00 01 00 00 or "true") or OpenType with TrueType or CFF outlines ("OTTO"): what
// stb_truetype reads. Anything else would fail inside the atlas build, where ImGui asserts.
bool looksLikeFont(const std::vector<char>& data) {
  if (data.size() < 12) return false;
  return std::memcmp(data.data(), "\x00\x01\x00\x00", 4) == 0 ||
         std::memcmp(data.data(), "true", 4) == 0 || std::memcmp(data.data(), "OTTO", 4) == 0;
}

}  // namespace

std::string shearlabFontPath() {
  const char* env = std::getenv("SHEARLAB_FONT");
  return env && *env ? env : SHEARLAB_DEFAULT_FONT;
}

bool trueTypeFontUsable(const std::string& path) {
  return looksLikeFont(readFile(path));
}

Glyphs availableGlyphs() {
  return trueTypeFontUsable(shearlabFontPath()) ? Glyphs::Unicode : Glyphs::Ascii;
}

ImFont* addShearlabFont(ImFontAtlas& atlas, float pixels, Glyphs* glyphs, const std::string& path) {
  const std::vector<char> data = readFile(path);
  ImFontConfig config;
  config.SizePixels = pixels;
  config.OversampleH = config.OversampleV = 1;  // snapped to pixels: crisp, and the same
  config.PixelSnapH = true;                     // on every machine
  if (looksLikeFont(data)) {
    // The atlas frees the data with IM_FREE, so it gets its own copy.
    void* copy = IM_ALLOC(data.size());
    std::memcpy(copy, data.data(), data.size());
    std::snprintf(config.Name, sizeof config.Name, "DejaVu Sans %.0fpx", pixels);
    if (ImFont* font = atlas.AddFontFromMemoryTTF(copy, static_cast<int>(data.size()), pixels,
                                                  &config, kGlyphRanges)) {
      if (glyphs) *glyphs = Glyphs::Unicode;
      return font;
    }
    IM_FREE(copy);  // not reached with ImGui 1.86, which takes the data or asserts
  }
  if (glyphs) *glyphs = Glyphs::Ascii;
  config.Name[0] = 0;
  return atlas.AddFontDefault(&config);
}

std::string symbol(const std::string& name, Glyphs glyphs) {
  for (const Symbol& s : kSymbols)
    if (name == s.name) return glyphs == Glyphs::Unicode ? s.unicode : s.ascii;
  throw std::invalid_argument("no symbol named '" + name + "'");
}

std::string withSymbols(const std::string& text, Glyphs glyphs) {
  std::string out;
  out.reserve(text.size());
  for (size_t i = 0; i < text.size(); ++i) {
    if (text[i] != '{') {
      out += text[i];
    } else if (i + 1 < text.size() && text[i + 1] == '{') {
      out += '{';
      ++i;
    } else {
      const size_t end = text.find('}', i);
      if (end == std::string::npos) throw std::invalid_argument("unclosed '{' in \"" + text + "\"");
      out += symbol(text.substr(i + 1, end - i - 1), glyphs);
      i = end;
    }
  }
  return out;
}

}  // namespace shearlab
