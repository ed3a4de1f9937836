#pragma once
// A small RGB raster with discs, rectangles and a 5x7 pixel font, written as PNG through zlib: the
// style map's picture. motionstyle-model links LibTorch, which brings Qt 5 with it, so Qt 6's
// QImage/QPainter cannot be used there (Qt 5 and Qt 6 cannot share a process).

#include "io/error.h"

#include <cstdint>
#include <filesystem>
#include <string_view>
#include <vector>

namespace ms::cli {

struct Rgb {
    std::uint8_t r = 0, g = 0, b = 0;
};

class Canvas
{
public:
    Canvas(int width, int height, Rgb background);
    int width() const { return m_width; }
    int height() const { return m_height; }
    Rgb pixel(int x, int y) const;

    void fillRect(int x, int y, int w, int h, Rgb colour);
    // An antialiased filled disc (coverage from the distance to the edge), `alpha` in [0, 1].
    void disc(double cx, double cy, double radius, Rgb colour, double alpha = 1.0);
    // Text in the 5x7 font, each font pixel `scale` pixels wide; letters are drawn lower case and
    // characters the font lacks as '?'. (x, y): the top left corner.
    void text(int x, int y, std::string_view s, Rgb colour, int scale = 1);
    static int textWidth(std::string_view s, int scale = 1);
    static int textHeight(int scale = 1) { return 7 * scale; }

    // 8-bit RGB PNG, written to a temporary file beside `file` and renamed over it.
    Status writePng(const std::filesystem::path& file) const;

private:
    void blend(int x, int y, Rgb c, double a);
    int m_width, m_height;
    std::vector<std::uint8_t> m_rgb;
};

} // namespace ms::cli
