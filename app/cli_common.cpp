// What every motionstyle command shares: the error line and the argument scanner.

#include "cli.h"

#include "io/limits.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>

namespace ms::cli {

int fail(const std::string& message, int code)
{
    std::fprintf(stderr, "motionstyle: error: %s\n", message.c_str());
    return code;
}

Arguments::Arguments(const std::vector<std::string>& args, const std::vector<std::string>& switches,
    const std::vector<std::string>& valued)
{
    auto contains = [](const std::vector<std::string>& list, const std::string& s) {
        for (const std::string& x : list)
            if (x == s)
                return true;
        return false;
    };
    for (std::size_t i = 0; i < args.size(); ++i) {
        const std::string& a = args[i];
        if (a == "-h" && contains(switches, "--help")) { // the short form every command takes
            m_flags.emplace_back("--help", "");
            continue;
        }
        if (a.size() > 2 && a.compare(0, 2, "--") == 0) {
            std::string name = a, inlineValue;
            bool hasInline = false;
            if (const auto eq = a.find('='); eq != std::string::npos) {
                name = a.substr(0, eq);
                inlineValue = a.substr(eq + 1);
                hasInline = true;
            }
            if (contains(valued, name)) {
                if (!hasInline) {
                    if (i + 1 >= args.size()) {
                        m_error = name + " needs a value";
                        return;
                    }
                    inlineValue = args[++i];
                }
                m_flags.emplace_back(name, inlineValue);
            } else if (contains(switches, name) && !hasInline) {
                m_flags.emplace_back(name, "");
            } else {
                m_error = "unknown option '" + a + "'";
                return;
            }
        } else {
            m_positionals.push_back(a);
        }
    }
}

bool Arguments::has(const std::string& flag) const
{
    for (const auto& [name, v] : m_flags)
        if (name == flag)
            return true;
    return false;
}

std::string Arguments::value(const std::string& flag, const std::string& fallback) const
{
    for (const auto& [name, v] : m_flags)
        if (name == flag)
            return v;
    return fallback;
}

std::vector<std::string> Arguments::values(const std::string& flag) const
{
    std::vector<std::string> out;
    for (const auto& [name, v] : m_flags)
        if (name == flag)
            out.push_back(v);
    return out;
}

std::vector<std::string> dataFolders(const Arguments& args)
{
    std::vector<std::string> out = args.values("--data");
    const auto& positionals = args.positionals();
    if (positionals.size() > 1)
        out.insert(out.end(), positionals.begin() + 1, positionals.end());
    return out;
}

bool parsePositive(const std::string& text, double& out)
{
    const char* end = text.data() + text.size();
    const auto [ptr, ec] = std::from_chars(text.data(), end, out);
    return ec == std::errc() && ptr == end && std::isfinite(out) && out > 0;
}

bool parseCount(const std::string& text, int& out)
{
    double d = 0;
    if (!parsePositive(text, d) || d != std::floor(d) || d > double(std::numeric_limits<int>::max()))
        return false;
    out = int(d);
    return true;
}

bool parseSeed(const std::string& text, int samples, unsigned long long& out)
{
    long long value = -1;
    const char* end = text.data() + text.size();
    const auto [ptr, ec] = std::from_chars(text.data(), end, value);
    if (ec != std::errc() || ptr != end || value < 0 || value > limits::kMaxSeed - (samples - 1))
        return false;
    out = static_cast<unsigned long long>(value);
    return true;
}

std::string seedRule(const std::string& flag, int samples)
{
    return flag + " needs an integer from 0 to " + std::to_string(limits::kMaxSeed - (samples - 1))
        + (samples > 1 ? " with " + std::to_string(samples) + " samples (sample k uses the seed + k)" : std::string());
}

} // namespace ms::cli
