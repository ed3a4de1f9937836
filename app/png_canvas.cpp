// PNG writing (zlib's deflate and CRC-32) and the raster primitives of the style map.

#include "png_canvas.h"

#include <zlib.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

namespace ms::cli {

namespace {

struct Glyph {
    char c;
    std::uint8_t rows[7]; // 5 bits a row, the most significant on the left
};

// Hand-drawn 5x7 glyphs: lower case letters, digits and the punctuation of file names and labels.
constexpr Glyph kFont[] = {
    { 'a', { 0x00, 0x00, 0x0e, 0x01, 0x0f, 0x11, 0x0f } },
    { 'b', { 0x10, 0x10, 0x1e, 0x11, 0x11, 0x11, 0x1e } },
    { 'c', { 0x00, 0x00, 0x0e, 0x10, 0x10, 0x11, 0x0e } },
    { 'd', { 0x01, 0x01, 0x0f, 0x11, 0x11, 0x11, 0x0f } },
    { 'e', { 0x00, 0x00, 0x0e, 0x11, 0x1f, 0x10, 0x0e } },
    { 'f', { 0x06, 0x09, 0x08, 0x1c, 0x08, 0x08, 0x08 } },
    { 'g', { 0x00, 0x00, 0x0f, 0x11, 0x0f, 0x01, 0x0e } },
    { 'h', { 0x10, 0x10, 0x16, 0x19, 0x11, 0x11, 0x11 } },
    { 'i', { 0x04, 0x00, 0x0c, 0x04, 0x04, 0x04, 0x0e } },
    { 'j', { 0x02, 0x00, 0x06, 0x02, 0x02, 0x12, 0x0c } },
    { 'k', { 0x10, 0x10, 0x12, 0x14, 0x18, 0x14, 0x12 } },
    { 'l', { 0x0c, 0x04, 0x04, 0x04, 0x04, 0x04, 0x0e } },
    { 'm', { 0x00, 0x00, 0x1a, 0x15, 0x15, 0x11, 0x11 } },
    { 'n', { 0x00, 0x00, 0x16, 0x19, 0x11, 0x11, 0x11 } },
    { 'o', { 0x00, 0x00, 0x0e, 0x11, 0x11, 0x11, 0x0e } },
    { 'p', { 0x00, 0x00, 0x1e, 0x11, 0x1e, 0x10, 0x10 } },
    { 'q', { 0x00, 0x00, 0x0f, 0x11, 0x0f, 0x01, 0x01 } },
    { 'r', { 0x00, 0x00, 0x16, 0x19, 0x10, 0x10, 0x10 } },
    { 's', { 0x00, 0x00, 0x0f, 0x10, 0x0e, 0x01, 0x1e } },
    { 't', { 0x08, 0x08, 0x1c, 0x08, 0x08, 0x09, 0x06 } },
    { 'u', { 0x00, 0x00, 0x11, 0x11, 0x11, 0x13, 0x0d } },
    { 'v', { 0x00, 0x00, 0x11, 0x11, 0x11, 0x0a, 0x04 } },
    { 'w', { 0x00, 0x00, 0x11, 0x11, 0x15, 0x15, 0x0a } },
    { 'x', { 0x00, 0x00, 0x11, 0x0a, 0x04, 0x0a, 0x11 } },
    { 'y', { 0x00, 0x00, 0x11, 0x11, 0x0f, 0x01, 0x0e } },
    { 'z', { 0x00, 0x00, 0x1f, 0x02, 0x04, 0x08, 0x1f } },
    { '0', { 0x0e, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0e } },
    { '1', { 0x04, 0x0c, 0x04, 0x04, 0x04, 0x04, 0x0e } },
    { '2', { 0x0e, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1f } },
    { '3', { 0x1f, 0x02, 0x04, 0x02, 0x01, 0x11, 0x0e } },
    { '4', { 0x02, 0x06, 0x0a, 0x12, 0x1f, 0x02, 0x02 } },
    { '5', { 0x1f, 0x10, 0x1e, 0x01, 0x01, 0x11, 0x0e } },
    { '6', { 0x06, 0x08, 0x10, 0x1e, 0x11, 0x11, 0x0e } },
    { '7', { 0x1f, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08 } },
    { '8', { 0x0e, 0x11, 0x11, 0x0e, 0x11, 0x11, 0x0e } },
    { '9', { 0x0e, 0x11, 0x11, 0x0f, 0x01, 0x02, 0x0c } },
    { '-', { 0x00, 0x00, 0x00, 0x0e, 0x00, 0x00, 0x00 } },
    { '_', { 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x1f } },
    { '.', { 0x00, 0x00, 0x00, 0x00, 0x00, 0x0c, 0x0c } },
    { ',', { 0x00, 0x00, 0x00, 0x00, 0x0c, 0x04, 0x08 } },
    { '(', { 0x02, 0x04, 0x08, 0x08, 0x08, 0x04, 0x02 } },
    { ')', { 0x08, 0x04, 0x02, 0x02, 0x02, 0x04, 0x08 } },
    { ':', { 0x00, 0x0c, 0x0c, 0x00, 0x0c, 0x0c, 0x00 } },
    { '/', { 0x00, 0x01, 0x02, 0x04, 0x08, 0x10, 0x00 } },
    { '=', { 0x00, 0x00, 0x1f, 0x00, 0x1f, 0x00, 0x00 } },
    { '+', { 0x00, 0x04, 0x04, 0x1f, 0x04, 0x04, 0x00 } },
    { '?', { 0x0e, 0x11, 0x01, 0x02, 0x04, 0x00, 0x04 } },
};

const Glyph* glyphOf(char c)
{
    c = char(std::tolower(static_cast<unsigned char>(c)));
    for (const Glyph& g : kFont)
        if (g.c == c)
            return &g;
    return nullptr;
}

void put32(std::string& s, std::uint32_t v)
{
    for (int shift = 24; shift >= 0; shift -= 8)
        s.push_back(char((v >> shift) & 0xff));
}

void chunk(std::string& out, const char* type, const std::string& data)
{
    put32(out, std::uint32_t(data.size()));
    const std::string body = std::string(type, 4) + data;
    out += body;
    put32(out, std::uint32_t(crc32(0L, reinterpret_cast<const Bytef*>(body.data()), uInt(body.size()))));
}

} // namespace

Canvas::Canvas(int width, int height, Rgb background)
    : m_width(std::max(1, width))
    , m_height(std::max(1, height))
    , m_rgb(std::size_t(m_width) * std::size_t(m_height) * 3)
{
    fillRect(0, 0, m_width, m_height, background);
}

Rgb Canvas::pixel(int x, int y) const
{
    const std::size_t at = (std::size_t(y) * std::size_t(m_width) + std::size_t(x)) * 3;
    return { m_rgb[at], m_rgb[at + 1], m_rgb[at + 2] };
}

void Canvas::blend(int x, int y, Rgb c, double a)
{
    if (x < 0 || y < 0 || x >= m_width || y >= m_height || a <= 0)
        return;
    a = std::min(a, 1.0);
    std::uint8_t* p = &m_rgb[(std::size_t(y) * std::size_t(m_width) + std::size_t(x)) * 3];
    const std::uint8_t src[3] = { c.r, c.g, c.b };
    for (int k = 0; k < 3; ++k)
        p[k] = std::uint8_t(std::lround(p[k] * (1 - a) + src[k] * a));
}

void Canvas::fillRect(int x, int y, int w, int h, Rgb colour)
{
    for (int yy = std::max(0, y); yy < std::min(m_height, y + h); ++yy)
        for (int xx = std::max(0, x); xx < std::min(m_width, x + w); ++xx)
            blend(xx, yy, colour, 1);
}

void Canvas::disc(double cx, double cy, double radius, Rgb colour, double alpha)
{
    const int x0 = int(std::floor(cx - radius - 1)), x1 = int(std::ceil(cx + radius + 1));
    const int y0 = int(std::floor(cy - radius - 1)), y1 = int(std::ceil(cy + radius + 1));
    for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) {
            const double d = std::hypot(x + 0.5 - cx, y + 0.5 - cy);
            blend(x, y, colour, alpha * std::clamp(radius + 0.5 - d, 0.0, 1.0));
        }
}

int Canvas::textWidth(std::string_view s, int scale)
{
    return s.empty() ? 0 : int(s.size()) * 6 * scale - scale;
}

void Canvas::text(int x, int y, std::string_view s, Rgb colour, int scale)
{
    for (char c : s) {
        if (c != ' ') {
            const Glyph* g = glyphOf(c);
            if (!g)
                g = glyphOf('?');
            for (int row = 0; row < 7; ++row)
                for (int col = 0; col < 5; ++col)
                    if (g->rows[row] & (0x10 >> col))
                        fillRect(x + col * scale, y + row * scale, scale, scale, colour);
        }
        x += 6 * scale;
    }
}

Status Canvas::writePng(const std::filesystem::path& file) const
{
    // Filter type 0 (none) before every row, then one zlib stream.
    std::string raw;
    raw.reserve(std::size_t(m_height) * (std::size_t(m_width) * 3 + 1));
    for (int y = 0; y < m_height; ++y) {
        raw.push_back('\0');
        raw.append(
            reinterpret_cast<const char*>(&m_rgb[std::size_t(y) * std::size_t(m_width) * 3]), std::size_t(m_width) * 3);
    }
    uLongf packedSize = compressBound(uLong(raw.size()));
    std::string packed(packedSize, '\0');
    if (compress2(reinterpret_cast<Bytef*>(packed.data()), &packedSize, reinterpret_cast<const Bytef*>(raw.data()),
            uLong(raw.size()), 6)
        != Z_OK)
        return makeError(Error::Kind::Io, "cannot compress the image", file);
    packed.resize(packedSize);

    std::string png = "\x89PNG\r\n\x1a\n";
    std::string ihdr;
    put32(ihdr, std::uint32_t(m_width));
    put32(ihdr, std::uint32_t(m_height));
    ihdr += std::string("\x08\x02\x00\x00\x00", 5); // 8 bits, RGB, deflate, no filter set, no interlace
    chunk(png, "IHDR", ihdr);
    chunk(png, "IDAT", packed);
    chunk(png, "IEND", {});

    const std::filesystem::path tmp = file.string() + ".tmp";
    {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        out.write(png.data(), std::streamsize(png.size()));
        if (!out.flush())
            return makeError(Error::Kind::Io, "cannot write the image", file);
    }
    std::error_code ec;
    std::filesystem::rename(tmp, file, ec);
    if (ec) {
        std::filesystem::remove(tmp, ec);
        return makeError(Error::Kind::Io, "cannot write the image", file);
    }
    return Ok {};
}

} // namespace ms::cli
