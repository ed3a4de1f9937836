#include "render/colour_index.h"

#include <cstdint>

namespace ms::render {

int loadedColourIndex(int n)
{
    return n < 0 ? 0 : n % kLoadedColours;
}

int resultColourIndex(const QString& identity)
{
    // A trailing number (the seed) is counted apart from the rest: seeds S, S+1, ... of one content
    // and style take consecutive colours, so up to kResultColours samples compared side by side
    // never share one.
    qsizetype digits = identity.size();
    while (digits > 0 && identity[digits - 1].isDigit())
        --digits;
    const QString family = identity.left(digits);
    const quint64 number = digits < identity.size() ? identity.mid(digits).toULongLong() : 0;
    // FNV-1a over the UTF-8 bytes: stable between runs (qHash is seeded per process).
    std::uint32_t h = 2166136261u;
    for (const char c : family.toUtf8()) {
        h ^= std::uint8_t(c);
        h *= 16777619u;
    }
    const std::uint64_t step = (std::uint64_t(h) + number) % std::uint64_t(kResultColours);
    return kLoadedColours + int(step);
}

} // namespace ms::render
