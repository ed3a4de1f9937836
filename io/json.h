#pragma once
// A small JSON reader for the project's own files (joint maps, dataset labels and manifests): the
// whole document in memory, every value with the line it starts on so that checks can name it.

#include "io/error.h"

#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace ms::io {

struct JsonValue {
    enum class Type { Null, Bool, Number, String, Array, Object } type = Type::Null;
    double number = 0; // Number, and Bool as 0 or 1
    std::string text; // String
    std::vector<JsonValue> items; // Array
    std::vector<std::pair<std::string, JsonValue>> members; // Object, in file order
    int line = 0; // 1-based line where the value starts

    const JsonValue* find(std::string_view key) const; // first member of that name, or null
};

// The document in `text`; a syntax error says where (line and column) and what was expected.
// Nesting deeper than 64 levels is refused instead of recursing without bound.
Result<JsonValue> parseJson(std::string_view text, const std::filesystem::path& file = {});

} // namespace ms::io
