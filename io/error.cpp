#include "io/error.h"

namespace ms {

std::string toDisplayString(const Error& error)
{
    std::string out;
    if (!error.file.empty()) {
        out += error.file.string();
        if (error.line > 0) {
            out += ':' + std::to_string(error.line);
            if (error.column > 0)
                out += ':' + std::to_string(error.column);
        }
        out += ": ";
    }
    out += error.message;
    return out;
}

} // namespace ms
