// motionstyle-model: the model commands of motionstyle (train, evaluate, stylize, styles, retarget, bench, map),
// started by motionstyle with the same arguments. A program of its own so that the clip commands
// never pay LibTorch's start-up.

#include "cli.h"

#include <string>
#include <vector>

int main(int argc, char** argv)
{
    using namespace ms::cli;
    struct Command {
        const char* name;
        int (*run)(const std::vector<std::string>&);
    };
    static constexpr Command kCommands[]
        = { { "stylize", runStylize }, { "styles", runStyles }, { "retarget", runRetarget }, { "train", runTrain },
              { "evaluate", runEvaluate }, { "bench", runBench }, { "map", runMap } };
    if (argc < 2)
        return fail("motionstyle-model is started by motionstyle: 'motionstyle --help' lists the commands", kUsage);
    const std::string name = argv[1];
    const std::vector<std::string> args(argv + 2, argv + argc);
    for (const Command& c : kCommands)
        if (name == c.name)
            return c.run(args);
    return fail("unknown command '" + name + "' (see 'motionstyle --help')", kUsage);
}
