#include "io/json.h"

#include <cctype>
#include <charconv>
#include <cstdint>

namespace ms::io {

const JsonValue* JsonValue::find(std::string_view key) const
{
    for (const auto& [k, v] : members)
        if (k == key)
            return &v;
    return nullptr;
}

namespace {

constexpr int kMaxDepth = 64;

class Parser
{
public:
    Parser(std::string_view s, const std::filesystem::path& file)
        : m_s(s)
        , m_file(file)
    { }

    Result<JsonValue> document()
    {
        JsonValue v;
        if (!value(v, 0))
            return m_error;
        skip();
        if (m_i != m_s.size()) {
            fail("expected the end of the document");
            return m_error;
        }
        return v;
    }

private:
    bool fail(const std::string& what)
    {
        int line = 1, column = 1;
        for (std::size_t k = 0; k < m_i && k < m_s.size(); ++k) {
            if (m_s[k] == '\n') {
                ++line;
                column = 1;
            } else {
                ++column;
            }
        }
        m_error = makeError(Error::Kind::Parse, what, m_file, line, column);
        return false;
    }
    int lineHere()
    {
        for (; m_lineScan < m_i; ++m_lineScan)
            m_line += m_s[m_lineScan] == '\n';
        return m_line;
    }
    void skip()
    {
        while (m_i < m_s.size() && std::isspace(static_cast<unsigned char>(m_s[m_i])))
            ++m_i;
    }
    bool literal(std::string_view word)
    {
        if (m_s.substr(m_i, word.size()) != word)
            return false;
        m_i += word.size();
        return true;
    }
    bool string(std::string& out)
    {
        ++m_i; // the opening quote
        while (m_i < m_s.size() && m_s[m_i] != '"') {
            char c = m_s[m_i];
            if (static_cast<unsigned char>(c) < 0x20)
                return fail("a string is not closed on its line");
            if (c == '\\') {
                if (++m_i >= m_s.size())
                    break;
                c = m_s[m_i];
                if (c == 'u') {
                    unsigned code = 0;
                    const auto* first = m_s.data() + m_i + 1;
                    if (m_i + 4 >= m_s.size() || std::from_chars(first, first + 4, code, 16).ptr != first + 4)
                        return fail("expected four hex digits after \\u");
                    m_i += 4;
                    // UTF-8 of a BMP code point (surrogate pairs are kept as two code points).
                    if (code < 0x80) {
                        out += char(code);
                    } else if (code < 0x800) {
                        out += char(0xC0 | (code >> 6));
                        out += char(0x80 | (code & 0x3F));
                    } else {
                        out += char(0xE0 | (code >> 12));
                        out += char(0x80 | ((code >> 6) & 0x3F));
                        out += char(0x80 | (code & 0x3F));
                    }
                } else {
                    out += c == 'n' ? '\n' : c == 't' ? '\t' : c == 'r' ? '\r' : c == 'b' ? '\b' : c == 'f' ? '\f' : c;
                }
            } else {
                out += c;
            }
            ++m_i;
        }
        if (m_i >= m_s.size())
            return fail("a string is not closed");
        ++m_i;
        return true;
    }
    bool value(JsonValue& out, int depth)
    {
        skip();
        if (m_i >= m_s.size())
            return fail("expected a value");
        out.line = lineHere();
        const char c = m_s[m_i];
        if (c == '{' || c == '[') {
            // Counted on the arrays and objects themselves: the 65th one is refused whatever it holds
            // (the check on every value let 65 levels of empty arrays through and refused 65 levels
            // of arrays only at the number inside).
            if (depth >= kMaxDepth)
                return fail("values are nested more than 64 deep");
            const bool object = c == '{';
            const char close = object ? '}' : ']';
            out.type = object ? JsonValue::Type::Object : JsonValue::Type::Array;
            ++m_i;
            skip();
            if (m_i < m_s.size() && m_s[m_i] == close) {
                ++m_i;
                return true;
            }
            while (true) {
                skip();
                JsonValue v;
                if (object) {
                    std::string key;
                    if (m_i >= m_s.size() || m_s[m_i] != '"')
                        return fail("expected a member name in quotes");
                    if (!string(key))
                        return false;
                    skip();
                    if (m_i >= m_s.size() || m_s[m_i] != ':')
                        return fail("expected ':' after the member name");
                    ++m_i;
                    if (!value(v, depth + 1))
                        return false;
                    out.members.emplace_back(std::move(key), std::move(v));
                } else {
                    if (!value(v, depth + 1))
                        return false;
                    out.items.push_back(std::move(v));
                }
                skip();
                if (m_i < m_s.size() && m_s[m_i] == ',') {
                    ++m_i;
                    continue;
                }
                if (m_i < m_s.size() && m_s[m_i] == close) {
                    ++m_i;
                    return true;
                }
                return fail(std::string("expected ',' or '") + close + "'");
            }
        }
        if (c == '"') {
            out.type = JsonValue::Type::String;
            return string(out.text);
        }
        if (literal("true") || literal("false")) {
            out.type = JsonValue::Type::Bool;
            out.number = c == 't' ? 1 : 0;
            return true;
        }
        if (literal("null"))
            return true;
        // from_chars is locale-independent, unlike istream >> double.
        const char* first = m_s.data() + m_i;
        const char* last = m_s.data() + m_s.size();
        if (*first == '+')
            return fail("expected a number without a '+' sign");
        const auto [ptr, ec] = std::from_chars(first, last, out.number);
        if (ec != std::errc() || ptr == first)
            return fail("expected a value (object, array, string, number, true, false or null)");
        out.type = JsonValue::Type::Number;
        m_i += std::size_t(ptr - first);
        return true;
    }

    std::string_view m_s;
    const std::filesystem::path& m_file;
    std::size_t m_i = 0;
    std::size_t m_lineScan = 0;
    int m_line = 1;
    Error m_error;
};

} // namespace

Result<JsonValue> parseJson(std::string_view text, const std::filesystem::path& file)
{
    return Parser(text, file).document();
}

} // namespace ms::io
