#include "render/colour_index.h"

#include <cstdint>

namespace ms::render {

int loadedColourIndex(int n)
{
    return n < 0 ? 0 : n % kLoadedColours;
}

int resultColourIndex(const QString& origin, unsigned long long seed)
{
    // FNV-1a over the UTF-8 bytes: stable between runs (qHash is seeded per process). The seed is
    // added apart, so that up to kResultColours samples of one request never share a colour.
    std::uint32_t h = 2166136261u;
    for (const char c : origin.toUtf8()) {
        h ^= std::uint8_t(c);
        h *= 16777619u;
    }
    return kLoadedColours + int((std::uint64_t(h) + seed) % std::uint64_t(kResultColours));
}

} // namespace ms::render
