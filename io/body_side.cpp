#include "io/body_side.h"

#include <cctype>
#include <string_view>

namespace ms::io {

SideMarker findSideMarker(const std::string& name)
{
    struct Pattern {
        std::string_view left, right;
    };
    // Whole words first (each spelling in turn, left before right).
    static const Pattern words[] = { { "Left", "Right" }, { "left", "right" }, { "LEFT", "RIGHT" } };
    for (const auto& [left, right] : words) {
        if (auto pos = name.find(left); pos != std::string::npos)
            return { NameSide::Left, pos, left.size() };
        if (auto pos = name.find(right); pos != std::string::npos)
            return { NameSide::Right, pos, right.size() };
    }
    // Then a lone letter between separators, or a leading L/R before a capital.
    static const std::string_view seps = "_.: -";
    auto isSep = [](char c) { return seps.find(c) != std::string_view::npos; };
    const std::size_t n = name.size();
    for (std::size_t i = 0; i < n && n >= 2; ++i) {
        const char c = name[i];
        const NameSide side = (c == 'L' || c == 'l') ? NameSide::Left
            : (c == 'R' || c == 'r')                 ? NameSide::Right
                                                     : NameSide::None;
        if (side == NameSide::None)
            continue;
        const bool startsWord = i == 0 || isSep(name[i - 1]);
        const bool endsWord = i + 1 == n || isSep(name[i + 1])
            || (i == 0 && std::isupper(static_cast<unsigned char>(name[1]))); // "LHipJoint", DAZ's "lShin"
        if (startsWord && endsWord)
            return { side, i, 1 };
    }
    return {};
}

std::string swapSideName(const std::string& name)
{
    const SideMarker m = findSideMarker(name);
    if (m.side == NameSide::None)
        return {};
    const std::string_view marker(name.data() + m.pos, m.length);
    std::string partner;
    if (m.length == 1) {
        const char c = marker[0];
        partner = std::string(1, c == 'L' ? 'R' : c == 'R' ? 'L' : c == 'l' ? 'r' : 'l');
    } else {
        static const std::string_view spellings[][2]
            = { { "Left", "Right" }, { "left", "right" }, { "LEFT", "RIGHT" } };
        for (const auto& s : spellings) {
            if (marker == s[0])
                partner = std::string(s[1]);
            else if (marker == s[1])
                partner = std::string(s[0]);
        }
    }
    return name.substr(0, m.pos) + partner + name.substr(m.pos + m.length);
}

} // namespace ms::io
