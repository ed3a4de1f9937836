// motionstyle: the command line for scripts and pipelines.
//
// The clip commands (info, convert) run here and never load LibTorch, whose start-up alone costs
// about 0.7 s. The model commands run in the companion program motionstyle-model (same arguments),
// which this program starts in its place.

#include "cli.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <unistd.h>
#include <vector>

namespace ms::cli {

namespace {

struct Command {
    const char* name;
    const char* summary;
    int (*run)(const std::vector<std::string>&); // nullptr: a model command (motionstyle-model)
};

constexpr Command kCommands[] = {
    { "info", "describe a clip: skeleton, channels, frames, fps, height, unit", runInfo },
    { "convert", "convert a clip between BVH, FBX and glTF, optionally resampled or mirrored", runConvert },
    { "stylize", "restyle a clip from a reference clip, a style label or the style prior", nullptr },
    { "styles", "list the style labels of the shipped stylizer", nullptr },
    { "retarget", "move a clip onto another humanoid skeleton (or the model's), with a joint map", nullptr },
    { "train", "train the autoencoder (AE/VAE), the global motion regressor or the stylizer", nullptr },
    { "evaluate", "measure a trained autoencoder and regressor: MPJPE and root error in mm", nullptr },
    { "bench", "time the stylizer pipeline and report its peak memory", nullptr },
    { "map", "a t-SNE map of the styles of a library of clips, as CSV and PNG", nullptr },
};

void printUsage(std::FILE* out)
{
    // "Usage:" as GNU programs write it: help2man makes it the man page's SYNOPSIS.
    std::fprintf(out, "Usage: motionstyle COMMAND [ARGS...]\n\ncommands:\n");
    for (const Command& c : kCommands)
        std::fprintf(out, "  %-10s %s\n", c.name, c.summary);
    std::fprintf(out, "\n'motionstyle COMMAND --help' describes one command.\n");
}

// motionstyle-model beside this program (build tree) or in the private folder it is installed to.
std::filesystem::path modelProgram()
{
    std::error_code ec;
    const std::filesystem::path dir = std::filesystem::read_symlink("/proc/self/exe", ec).parent_path();
    for (const std::filesystem::path& p : { dir / "motionstyle-model", dir / MS_HELPER_FROM_BIN / "motionstyle-model" })
        if (::access(p.c_str(), X_OK) == 0)
            return p;
    return {};
}

} // namespace

} // namespace ms::cli

int main(int argc, char** argv)
{
    using namespace ms::cli;
    if (argc < 2) {
        printUsage(stderr);
        return kUsage;
    }
    std::string name = argv[1];
    std::vector<char*> helpArgv; // "help info" is "info --help"
    if (name == "help" && argc > 2) {
        name = argv[2];
        helpArgv = { argv[0], argv[2], const_cast<char*>("--help"), nullptr };
        argv = helpArgv.data();
        argc = 3;
    }
    if (name == "--help" || name == "-h" || name == "help") {
        printUsage(stdout);
        return kOk;
    }
    if (name == "--version") {
        std::printf("motionstyle %s\n", MS_VERSION);
        return kOk;
    }
    const std::vector<std::string> args(argv + 2, argv + argc);
    for (const Command& c : kCommands) {
        if (name != c.name)
            continue;
        if (c.run)
            return c.run(args);
        const std::filesystem::path program = modelProgram();
        if (program.empty())
            return fail("'" + name + "' needs motionstyle-model, which is not installed beside motionstyle");
        std::fflush(stdout);
        argv[0] = const_cast<char*>("motionstyle");
        ::execv(program.c_str(), argv);
        return fail("cannot start " + program.string() + ": " + std::strerror(errno));
    }
    return fail("unknown command '" + name + "' (see 'motionstyle --help')", kUsage);
}
