// motionstyle: the command line for scripts and pipelines.

#include "cli.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

namespace ms::cli {

namespace {

struct Command {
    const char* name;
    const char* summary;
    int (*run)(const std::vector<std::string>&);
};

constexpr Command kCommands[] = {
    {"info", "describe a clip: skeleton, channels, frames, fps, height, unit", runInfo},
    {"convert", "convert a clip between BVH, FBX and glTF, optionally resampled or mirrored", runConvert},
    {"train", "train the motion autoencoder (AE/VAE) or the global motion regressor", runTrain},
    {"evaluate", "measure a trained autoencoder and regressor: MPJPE and root error in mm", runEvaluate},
};

void printUsage(std::FILE* out)
{
    std::fprintf(out, "usage: motionstyle COMMAND [ARGS...]\n\ncommands:\n");
    for (const Command& c : kCommands)
        std::fprintf(out, "  %-10s %s\n", c.name, c.summary);
    std::fprintf(out, "\n'motionstyle COMMAND --help' describes one command.\n");
}

} // namespace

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

} // namespace ms::cli

int main(int argc, char** argv)
{
    using namespace ms::cli;
    if (argc < 2) {
        printUsage(stderr);
        return kUsage;
    }
    const std::string name = argv[1];
    if (name == "help" && argc > 2) { // "help info" is "info --help"
        for (const Command& c : kCommands)
            if (argv[2] == std::string(c.name))
                return c.run({ "--help" });
        return fail("unknown command '" + std::string(argv[2]) + "' (see 'motionstyle --help')", kUsage);
    }
    if (name == "--help" || name == "-h" || name == "help") {
        printUsage(stdout);
        return kOk;
    }
    if (name == "--version") {
        std::printf("motionstyle 0.1.0\n");
        return kOk;
    }
    const std::vector<std::string> args(argv + 2, argv + argc);
    for (const Command& c : kCommands)
        if (name == c.name)
            return c.run(args);
    return fail("unknown command '" + name + "' (see 'motionstyle --help')", kUsage);
}
