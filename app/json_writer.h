#pragma once
// The command line's JSON writer is io's (io/json_writer.h), under the names the CLI uses.

#include "io/json_writer.h"

namespace ms::cli {
using io::jsonEscape;
using io::JsonWriter;
} // namespace ms::cli
