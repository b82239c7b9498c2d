// The main view drawn once per new picture into an off-screen colour buffer and copied to the
// window every frame: with 20,000 disks a software GL spends tens of milliseconds on the
// disks, and the panels, plots and mouse must stay responsive between two snapshots.
#pragma once
#include <cstdint>
#include <string>

namespace shearlab {

class ViewCache {
 public:
  ViewCache() = default;
  ~ViewCache();  // with the window's context current
  ViewCache(const ViewCache&) = delete;
  ViewCache& operator=(const ViewCache&) = delete;

  // True when `key` (what the picture depends on) or the size changed: then the target is
  // bound (origin 0, 0; size width x height) and the caller draws, then calls finish().
  bool begin(const std::string& key, int width, int height);
  void finish();  // back to the window's framebuffer
  // Copies the picture to the window's framebuffer with its bottom-left at (x, y).
  void show(int x, int y) const;
  int64_t redraws() const { return redraws_; }
  void invalidate() { key_.clear(); }

 private:
  unsigned fbo_ = 0, color_ = 0;
  int width_ = 0, height_ = 0;
  std::string key_;
  int64_t redraws_ = 0;
};

}  // namespace shearlab
