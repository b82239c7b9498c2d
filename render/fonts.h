// The text font of frames, plots and the window: DejaVu Sans (Debian's fonts-dejavu-core) with
// Greek and the symbols of the legends, or Dear ImGui's built-in ASCII font when that file is
// missing. Which of the two is loaded decides how symbols are written: symbol("mu", glyphs) is
// "μ" with the TrueType font and "mu" without it, the one place that decides.
#pragma once
#include <string>

struct ImFontAtlas;
struct ImFont;

namespace shearlab {

// What the loaded font can draw: ASCII only (ImGui's built-in ProggyClean) or also the Greek
// letters and symbols of the glyph ranges below (the TrueType font).
enum class Glyphs { Ascii, Unicode };

// The TrueType font file: $SHEARLAB_FONT when set (tests point it at a missing file to get
// the fallback), else DejaVuSans.ttf where fonts-dejavu-core installs it.
std::string shearlabFontPath();
// Whether `path` holds a TrueType/OpenType font that can be loaded (exists, readable, magic).
bool trueTypeFontUsable(const std::string& path);
// Glyphs of the font addShearlabFont would load now.
Glyphs availableGlyphs();

// Adds the font at `pixels` to `atlas` (before it is built): the TrueType font of `path`
// with Basic Latin, Latin-1, Greek, combining marks, sub- and superscripts and mathematical
// operators, or, when it cannot be loaded, the built-in font. Returns the font and, in
// `glyphs`, which one it is. The atlas is not built here.
ImFont* addShearlabFont(ImFontAtlas& atlas, float pixels, Glyphs* glyphs = nullptr,
                        const std::string& path = shearlabFontPath());

// A symbol's text: Unicode (UTF-8) with the TrueType font, the ASCII name without it.
// Names: mu, mu_p, phi, chi, gamma_dot, Delta, omega, omega_a, Omega, eta0, sigma, theta,
// approx, pm, propto, times, sub_p. An unknown name throws std::invalid_argument.
std::string symbol(const std::string& name, Glyphs glyphs);
// `text` with every {name} replaced by symbol(name, glyphs), e.g.
// withSymbols("|V - V^a| / ({gamma_dot} D)", g); "{{" is a literal "{".
std::string withSymbols(const std::string& text, Glyphs glyphs);

// Calls f(codepoint) for each character of UTF-8 `text` (an invalid byte as U+FFFD).
template <class F>
void forEachCodepoint(const std::string& text, F f) {
  for (size_t i = 0; i < text.size();) {
    const auto b = static_cast<unsigned char>(text[i]);
    unsigned cp = 0xFFFD;
    size_t n = 1;
    if (b < 0x80) {
      cp = b;
    } else if ((b >> 5) == 0x6 || (b >> 4) == 0xE || (b >> 3) == 0x1E) {
      n = (b >> 5) == 0x6 ? 2 : (b >> 4) == 0xE ? 3 : 4;
      cp = b & (n == 2 ? 0x1F : n == 3 ? 0x0F : 0x07);
      if (i + n > text.size()) n = text.size() - i, cp = 0xFFFD;
      for (size_t k = 1; k < n && cp != 0xFFFD; ++k) {
        const auto c = static_cast<unsigned char>(text[i + k]);
        if ((c >> 6) != 0x2) {
          cp = 0xFFFD, n = k;
          break;
        }
        cp = (cp << 6) | (c & 0x3F);
      }
    }
    f(cp);
    i += n;
  }
}

}  // namespace shearlab
