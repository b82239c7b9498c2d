// The text font (render/fonts.h): DejaVu Sans with Greek letters in the atlas when it is
// installed, legends and headers then written μ, φ, χ, γ̇; ImGui's built-in font and the ASCII
// names (mu, phi, gamma_dot) when the file is missing, with frames still drawn.
#include <gtest/gtest.h>
#include <imgui.h>

#include <cstdlib>
#include <string>
#include <vector>

#include "golden_scene.h"
#include "render/builtin_modes.h"
#include "render/fonts.h"
#include "render/info_overlay.h"
#include "render_fixture.h"

namespace shearlab::testing {
namespace {

// The characters the legends, headers and plots use.
constexpr unsigned kGreek[] = {
    0x03BC /* μ */, 0x03C6 /* φ */, 0x03C7 /* χ */, 0x03B3 /* γ */, 0x0307 /* combining dot */,
    0x0394 /* Δ */, 0x03C9 /* ω */, 0x03B7 /* η */, 0x03A9 /* Ω */, 0x2248 /* ≈ */,
    0x00B1 /* ± */, 0x221D /* ∝ */, 0x2265 /* ≥ */};

std::string allText(const Legend& l) {
  std::string all = l.title;
  if (l.bar) all += " " + l.bar->title;
  for (const auto& n : l.notes) all += " " + n;
  for (const auto& e : l.entries) all += " " + e.label;
  return all;
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// Sets an environment variable for one scope.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) {
    if (const char* old = std::getenv(name)) had_ = true, old_ = old;
    setenv(name, value, 1);
  }
  ~ScopedEnv() {
    if (had_)
      setenv(name_, old_.c_str(), 1);
    else
      unsetenv(name_);
  }

 private:
  const char* name_;
  bool had_ = false;
  std::string old_;
};

void requireFont() {
  ASSERT_TRUE(trueTypeFontUsable(shearlabFontPath()))
      << shearlabFontPath() << " cannot be read: install fonts-dejavu-core";
}

TEST(Fonts, SymbolsAreGreekWithTheFontAndAsciiWithout) {
  EXPECT_EQ(symbol("mu", Glyphs::Unicode), "\u03BC");
  EXPECT_EQ(symbol("mu", Glyphs::Ascii), "mu");
  EXPECT_EQ(symbol("gamma_dot", Glyphs::Unicode), "\u03B3\u0307");
  EXPECT_EQ(symbol("gamma_dot", Glyphs::Ascii), "gamma_dot");
  EXPECT_EQ(symbol("pm", Glyphs::Ascii), "+-");
  EXPECT_EQ(withSymbols("{mu}_p = 0, {{x}", Glyphs::Unicode), "\u03BC_p = 0, {x}");
  EXPECT_EQ(withSymbols("({omega} - {omega}^a) / {gamma_dot}", Glyphs::Ascii),
            "(omega - omega^a) / gamma_dot");
  EXPECT_THROW(symbol("no_such_symbol", Glyphs::Unicode), std::invalid_argument);
  EXPECT_THROW(withSymbols("{mu", Glyphs::Ascii), std::invalid_argument);
}

TEST(Fonts, Utf8IsDecodedByCodepoint) {
  std::vector<unsigned> cps;
  forEachCodepoint("a\u03BC\u03B3\u0307\u2248", [&](unsigned c) { cps.push_back(c); });
  EXPECT_EQ(cps, (std::vector<unsigned>{'a', 0x03BC, 0x03B3, 0x0307, 0x2248}));
  cps.clear();
  forEachCodepoint(std::string("x\xCE", 2), [&](unsigned c) { cps.push_back(c); });  // torn
  EXPECT_EQ(cps, (std::vector<unsigned>{'x', 0xFFFD}));
}

TEST(Fonts, TheAtlasHasTheGreekGlyphsWithTheTrueTypeFont) {
  requireFont();
  ImFontAtlas atlas;
  Glyphs glyphs = Glyphs::Ascii;
  ImFont* font = addShearlabFont(atlas, 13, &glyphs);
  ASSERT_NE(font, nullptr);
  EXPECT_EQ(glyphs, Glyphs::Unicode);
  ASSERT_TRUE(atlas.Build());
  for (const unsigned cp : kGreek) {
    const ImFontGlyph* g = font->FindGlyphNoFallback(static_cast<ImWchar>(cp));
    ASSERT_NE(g, nullptr) << "no glyph U+" << std::hex << cp;
    if (cp != 0x0307) {
      EXPECT_GT(g->AdvanceX, 0) << std::hex << cp;
    }
  }
  // The dot of γ̇ takes no room of its own: it sits over the γ before it.
  EXPECT_EQ(font->FindGlyphNoFallback(0x0307)->AdvanceX, 0);
}

TEST(Fonts, AMissingFileFallsBackToTheBuiltInAsciiFont) {
  ImFontAtlas atlas;
  Glyphs glyphs = Glyphs::Unicode;
  ImFont* font = addShearlabFont(atlas, 13, &glyphs, kMissingFont);
  ASSERT_NE(font, nullptr);
  EXPECT_EQ(glyphs, Glyphs::Ascii);
  ASSERT_TRUE(atlas.Build());
  EXPECT_NE(font->FindGlyphNoFallback('A'), nullptr);
  EXPECT_EQ(font->FindGlyphNoFallback(0x03BC), nullptr);
  {
    ScopedEnv env("SHEARLAB_FONT", kMissingFont);
    EXPECT_EQ(shearlabFontPath(), kMissingFont);
    EXPECT_EQ(availableGlyphs(), Glyphs::Ascii);
  }
  EXPECT_FALSE(trueTypeFontUsable("/etc/hostname")) << "not a font: refused before ImGui sees it";
}

TEST(Fonts, FramesWriteGreekLegendsAndHeadersWithTheFont) {
  requireFont();
  OffscreenRenderer r(kGoldenWidth, kGoldenHeight);
  ASSERT_EQ(r.glyphs(), Glyphs::Unicode);
  const Snapshot s = goldenSnapshot();
  ColorModeOptions o;
  o.glyphs = r.glyphs();  // what Renderer::draw passes its modes
  const std::string contacts = allText(makeContactsMode()->colorize(s, o).legend);
  EXPECT_TRUE(contains(contacts, "\u03BC_p")) << contacts;
  EXPECT_FALSE(contains(contacts, "mu_p")) << contacts;
  const std::string rotation = allText(makeRotationMode()->colorize(s, o).legend);
  EXPECT_TRUE(contains(rotation, "\u03C9")) << rotation;
  EXPECT_TRUE(contains(rotation, "\u03B3\u0307")) << rotation;
  EXPECT_TRUE(contains(rotation, "\u00B1")) << rotation;
  const std::vector<std::string> header = overlayLines(s, r.glyphs());
  ASSERT_EQ(header.size(), 2u);
  EXPECT_TRUE(contains(header[1], "\u03BC 0.420")) << header[1];
  EXPECT_TRUE(contains(header[1], "\u03C6 0.812")) << header[1];
  EXPECT_TRUE(contains(header[1], "\u03C7 0.310")) << header[1];
}

// Pixels of the header band that carry text.
size_t headerInk(const RgbaImage& image, const FrameLayout& l) {
  size_t ink = 0;
  for (int y = 0; y < int(l.header.h); ++y)
    for (int x = 0; x < image.width; ++x) ink += image.at(x, y).r < 100;
  return ink;
}

TEST(Fonts, WithoutTheFontFramesFallBackToAsciiAndAreStillDrawn) {
  const std::string font = shearlabFontPath();
  ScopedEnv env("SHEARLAB_FONT", kMissingFont);  // where every renderer looks by default
  OffscreenRenderer r(kGoldenWidth, kGoldenHeight);
  ASSERT_EQ(r.glyphs(), Glyphs::Ascii);
  const Snapshot s = goldenSnapshot();
  ColorModeOptions o;
  o.glyphs = r.glyphs();
  const std::string contacts = allText(makeContactsMode()->colorize(s, o).legend);
  EXPECT_TRUE(contains(contacts, "mu_p")) << contacts;
  EXPECT_FALSE(contains(contacts, "\u03BC")) << contacts;
  EXPECT_TRUE(contains(allText(makeRotationMode()->colorize(s, o).legend), "gamma_dot"));
  EXPECT_TRUE(contains(overlayLines(s, r.glyphs())[1], "mu 0.420"));
  const RgbaImage ascii = r.render(s, "rotation");
  EXPECT_GT(headerInk(ascii, r.layout(s)), 50u) << "no text in the header";
  // The same frame drawn with the font differs in its text only.
  if (trueTypeFontUsable(font)) {
    OffscreenRenderer withFont(kGoldenWidth, kGoldenHeight, font);
    const RgbaImage greek = withFont.render(s, "rotation");
    const FrameLayout l = r.layout(s);
    EXPECT_GT(headerInk(greek, l), 50u);
    size_t differ = 0;
    for (int y = int(l.box.y) + 4; y < int(l.box.y + l.box.h) - 4; ++y)
      for (int x = int(l.box.x) + 4; x < int(l.box.x + l.box.w) - 4; ++x)
        differ += colorDistance(ascii.at(x, y), greek.at(x, y)) > 0;
    EXPECT_EQ(differ, 0u) << "the font changed pixels inside the box";
  }
}

}  // namespace
}  // namespace shearlab::testing
