#pragma once
// A minimal streaming JSON writer: the command line's --json outputs (compact, one object per
// command) and the studio's project files (indented, so that a reader's line numbers mean
// something). The one JSON writer of the project; io/json.h reads.

#include <string>
#include <string_view>
#include <vector>

namespace ms::io {

class JsonWriter
{
public:
    // indent > 0: one value a line, nested `indent` spaces deeper; 0: compact.
    explicit JsonWriter(int indent = 0)
        : m_indent(indent)
    { }
    JsonWriter& beginObject();
    JsonWriter& endObject();
    JsonWriter& beginArray();
    JsonWriter& endArray();
    JsonWriter& key(std::string_view k);
    JsonWriter& value(std::string_view v);
    JsonWriter& value(const char* v) { return value(std::string_view(v)); }
    JsonWriter& value(double v);
    JsonWriter& value(int v);
    JsonWriter& value(unsigned long long v);
    JsonWriter& value(bool v);
    JsonWriter& null();
    const std::string& str() const { return m_out; }

private:
    void separate();
    void newline(std::size_t depth);
    void close(char bracket);
    std::string m_out;
    std::vector<bool> m_first; // per open container: no element written yet
    bool m_afterKey = false;
    int m_indent = 0;
};

std::string jsonEscape(std::string_view s);

} // namespace ms::io
