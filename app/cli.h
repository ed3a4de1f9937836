#pragma once
// The `motionstyle` command line: one function per command. Exit status 0 on success, 1 when the
// work failed, 2 for bad usage, 3 when some clips of a batch failed (the others are done); errors
// are one line on stderr ("motionstyle: error: ...").

#include <string>
#include <vector>

namespace ms::cli {

enum ExitCode { kOk = 0, kFailed = 1, kUsage = 2, kSomeFailed = 3 };

int runInfo(const std::vector<std::string>& args);
int runConvert(const std::vector<std::string>& args);
int runTrain(const std::vector<std::string>& args);
int runEvaluate(const std::vector<std::string>& args);
int runEvaluateStylizer(const std::vector<std::string>& args); // argv[0] == "stylizer"
int runStylize(const std::vector<std::string>& args);
int runStyles(const std::vector<std::string>& args);
int runRetarget(const std::vector<std::string>& args);
int runBench(const std::vector<std::string>& args);
int runMap(const std::vector<std::string>& args);

// Prints "motionstyle: error: <message>" on stderr and returns `code`.
int fail(const std::string& message, int code = kFailed);

// A tiny argument scanner: flags with or without a value, and positionals, in any order.
class Arguments
{
public:
    // `valued` lists the flags that take a value ("--fps"); every other "--x" is a switch.
    Arguments(const std::vector<std::string>& args, const std::vector<std::string>& switches,
        const std::vector<std::string>& valued);
    bool ok() const { return m_error.empty(); }
    const std::string& error() const { return m_error; }
    bool has(const std::string& flag) const;
    std::string value(const std::string& flag, const std::string& fallback = {}) const;
    // Every value of a flag that may be repeated ("--data a --data b"), in order.
    std::vector<std::string> values(const std::string& flag) const;
    const std::vector<std::string>& positionals() const { return m_positionals; }

private:
    std::vector<std::pair<std::string, std::string>> m_flags;
    std::vector<std::string> m_positionals;
    std::string m_error;
};

// The data folders of train/evaluate: every --data value, then the positionals after the first
// (so "--data a b c" takes all three).
std::vector<std::string> dataFolders(const Arguments& args);

// Parses a positive finite number; false on anything else.
bool parsePositive(const std::string& text, double& out);
// Parses a positive whole number that fits an int (counts, threads, frame numbers); false on anything
// else.
bool parseCount(const std::string& text, int& out);

// Parses the seed of a run of `samples` samples: a whole number from 0 to ms::limits::kMaxSeed -
// (samples - 1), since sample k uses seed + k and every seed a result's name shows must be accepted
// back. False on anything else; seedRule() is the message that says the range.
bool parseSeed(const std::string& text, int samples, unsigned long long& out);
std::string seedRule(const std::string& flag, int samples);

} // namespace ms::cli
