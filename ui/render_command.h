// `shearlab render STATE.xyz --out FRAME.png [--color MODE] [--size WxH] [--arrows]
//  [--range X] [--contacts FILE]`: one picture of a saved state, for figures.
#pragma once
#include <string>
#include <vector>

namespace shearlab {

// 0 written, 2 bad input (usage, unreadable state, unknown mode), 1 rendering failed or this
// build has no off-screen rendering.
int renderCommand(const std::vector<std::string>& args);

}  // namespace shearlab
