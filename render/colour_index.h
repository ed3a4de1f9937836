#pragma once
// Which palette colour a clip takes (render/palette.h has the colours). Clips opened from files take
// the first kLoadedColours in turn; results (samples, favourites, the mix) take one of the others,
// chosen by what made them, so a result keeps its colour through restyles, stars and re-rolls and
// never takes the colour of the clip it was made from. Qt Core only (the document uses it).

#include <QString>

namespace ms::render {

inline constexpr int kLoadedColours = 6;
inline constexpr int kResultColours = 8;
inline constexpr int kPaletteSize = kLoadedColours + kResultColours;

// The palette index of the `n`-th clip opened from a file (n = 0, 1, ...).
int loadedColourIndex(int n);
// The palette index of a result by what made it: the same origin ("content · style") and seed always
// give the same index, one of the result colours, and seeds one apart of one origin neighbouring ones.
int resultColourIndex(const QString& origin, unsigned long long seed);

} // namespace ms::render
