#include "render/colour_index.h"

#include <cstdint>

namespace ms::render {

int loadedColourIndex(int n)
{
    return n < 0 ? 0 : n % kLoadedColours;
}

int resultColourIndex(const QString& identity)
{
    // FNV-1a over the UTF-8 bytes: stable between runs (qHash is seeded per process).
    std::uint32_t h = 2166136261u;
    for (const char c : identity.toUtf8()) {
        h ^= std::uint8_t(c);
        h *= 16777619u;
    }
    return kLoadedColours + int(h % std::uint32_t(kResultColours));
}

} // namespace ms::render
