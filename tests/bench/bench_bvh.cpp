// bench_bvh: BVH reading throughput, measured side by side in one process, single thread.
//
//   bench_bvh [--repeat N] [--json] [--limit K] [--only LIST] [DIR|FILE ...]
//   bench_bvh --wide N
//
// Reads every .bvh under the given folders (recursively; default MS_BENCH_DEFAULT_DATA, the
// Bandai-Namco dataset-2) and times, in the same run:
//   ours_file    ms::io::readBvh(path)                      (page cache warm: one untimed pass first)
//   ours_memory  ms::io::parseBvh(bytes already in memory)
//   assimp       Assimp::Importer::ReadFile(path, 0), a new importer per file (pitfall 24)
//   ceiling      a std::from_chars loop over every token of the bytes in memory (parse ceiling)
//   read_bytes   ms::io::readFileBytes(path) only (the I/O share of ours_file)
// Each method does a full pass over all files per repeat; the methods are interleaved inside each
// repeat so that the VM's speed drift hits them alike. Reported: MB (10^6 bytes), the median of
// the repeats in wall-clock seconds and MB/s, the same by this thread's CPU time (on a shared VM the
// wall clock also counts time the core spent on other processes), failures (with the first error),
// and ours/Assimp ratios. The wall-clock figures are the headline ones.
//
// --wide N instead times parseBvh on generated skeletons of N, 2N and 4N joints side by side under one
// root (one frame): a reader linear in the joint count takes twice as long for twice the joints, a
// quadratic one four times (the duplicate-name check once scanned every earlier joint).
//
// --limit K takes only the first K files (sorted by path); --only takes a comma list of the method
// names above (for profiling one of them, e.g. under callgrind). Exit status: 0, 2 when our reader
// failed on a file, 64 on a usage error.

#include "app/json_writer.h"
#include "io/bvh.h"
#include "io/file_io.h"

#include <assimp/Importer.hpp>
#include <assimp/scene.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <functional>
#include <iostream>
#include <sstream>
#include <string>
#include <string_view>
#include <time.h>
#include <utility>
#include <vector>

#ifndef MS_BENCH_DEFAULT_DATA
#define MS_BENCH_DEFAULT_DATA "../shared/data/bandai-namco/dataset-2"
#endif

namespace fs = std::filesystem;

namespace {

struct Method {
    using Run = std::function<bool(std::size_t fileIndex, std::string& error)>; // one file; false = failed
    Method(std::string n, std::string d, Run r)
        : name(std::move(n))
        , description(std::move(d))
        , run(std::move(r))
    { }
    std::string name;
    std::string description;
    Run run;
    std::vector<double> seconds; // wall clock, one entry per repeat
    std::vector<double> cpuSeconds; // this thread's CPU time, one entry per repeat
    int failures = 0; // in the last repeat
    std::string firstError;
    static double medianOf(std::vector<double> s)
    {
        std::sort(s.begin(), s.end());
        if (s.empty())
            return 0;
        return s.size() % 2 ? s[s.size() / 2] : 0.5 * (s[s.size() / 2 - 1] + s[s.size() / 2]);
    }
    double median() const { return medianOf(seconds); }
    double cpuMedian() const { return medianOf(cpuSeconds); }
};

// CPU time of the calling thread: on a shared 2-core VM it leaves out the time other processes
// held the core (cache and memory contention still count).
double threadCpuSeconds()
{
    timespec ts {};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

bool hasBvhExtension(const fs::path& p)
{
    std::string ext = p.extension().string();
    for (char& c : ext)
        if (c >= 'A' && c <= 'Z')
            c = char(c - 'A' + 'a');
    return ext == ".bvh";
}

std::string jsonString(std::string_view s)
{
    return ms::cli::jsonEscape(s);
}

std::string fmt(const char* format, double v)
{
    char buf[64];
    std::snprintf(buf, sizeof buf, format, v);
    return buf;
}

// The from_chars ceiling: every whitespace-separated token that parses as a double is converted.
// This is the least any reader must do; it neither checks structure nor stores anything.
double tokenLoop(std::string_view text, std::size_t& numbers)
{
    const char* p = text.data();
    const char* end = p + text.size();
    double sum = 0;
    while (p < end) {
        while (p < end && (*p == ' ' || *p == '\t' || *p == '\n' || *p == '\r'))
            ++p;
        const char* q = p;
        while (q < end && !(*q == ' ' || *q == '\t' || *q == '\n' || *q == '\r'))
            ++q;
        if (q > p) {
            double v;
            const auto [ptr, ec] = std::from_chars(p, q, v);
            if (ec == std::errc() && ptr == q) {
                sum += v;
                ++numbers;
            }
        }
        p = q;
    }
    return sum;
}

// A hierarchy of `joints` joints under one root, with one frame of values.
std::string wideSkeleton(int joints)
{
    std::string text = "HIERARCHY\nROOT Root\n{\nOFFSET 0 0 0\nCHANNELS 3 Zrotation Xrotation Yrotation\n";
    for (int i = 0; i < joints; ++i)
        text += "JOINT joint_" + std::to_string(i) + "\n{\nOFFSET 1 2 3\nCHANNELS 1 Xrotation\n}\n";
    text += "}\nMOTION\nFrames: 1\nFrame Time: 0.1\n0 0 0";
    for (int i = 0; i < joints; ++i)
        text += " 5";
    text += "\n";
    return text;
}

int runWide(int n)
{
    double previous = 0;
    for (int joints : { n, 2 * n, 4 * n }) {
        const std::string text = wideSkeleton(joints);
        const auto t0 = std::chrono::steady_clock::now();
        const auto clip = ms::io::parseBvh(text, "wide.bvh");
        const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        if (!clip) {
            std::cerr << "bench_bvh: " << ms::toDisplayString(clip.error()) << "\n";
            return 2;
        }
        std::printf("  %7d joints  %8.2f MB  %9.4f s", joints, double(text.size()) / 1e6, s);
        if (previous > 0)
            std::printf("  x%.2f for twice the joints", s / previous);
        std::printf("\n");
        previous = s;
    }
    return 0;
}

void usage()
{
    std::cerr
        << "usage: bench_bvh [--repeat N] [--json] [--limit K] [--only ours_file,ours_memory,assimp,ceiling,read_bytes]"
           " [DIR|FILE ...]\n"
           "       bench_bvh --wide N\n"
           "default DIR: " MS_BENCH_DEFAULT_DATA "\n";
}

} // namespace

int main(int argc, char** argv)
{
    int repeat = 3;
    bool json = false;
    long limit = -1;
    std::string only;
    std::vector<fs::path> roots;
    for (int i = 1; i < argc; ++i) {
        const std::string_view a = argv[i];
        if (a == "--repeat" && i + 1 < argc) {
            repeat = std::atoi(argv[++i]);
        } else if (a == "--json") {
            json = true;
        } else if (a == "--limit" && i + 1 < argc) {
            limit = std::atol(argv[++i]);
        } else if (a == "--only" && i + 1 < argc) {
            only = argv[++i];
        } else if (a == "--wide" && i + 1 < argc) {
            const int n = std::atoi(argv[++i]);
            if (n < 1) {
                std::cerr << "bench_bvh: --wide needs a joint count >= 1\n";
                return 64;
            }
            return runWide(n);
        } else if (a == "-h" || a == "--help") {
            usage();
            return 0;
        } else if (!a.empty() && a[0] == '-') {
            std::cerr << "bench_bvh: unknown option " << a << "\n";
            usage();
            return 64;
        } else {
            roots.emplace_back(a);
        }
    }
    if (repeat < 1) {
        std::cerr << "bench_bvh: --repeat needs a number >= 1\n";
        return 64;
    }
    if (roots.empty())
        roots.emplace_back(MS_BENCH_DEFAULT_DATA);

    // --- the file list ---------------------------------------------------------------------------
    std::vector<fs::path> files;
    for (const fs::path& root : roots) {
        std::error_code ec;
        if (fs::is_regular_file(root, ec)) {
            files.push_back(root);
            continue;
        }
        if (!fs::is_directory(root, ec)) {
            std::cerr << "bench_bvh: not a folder or file: " << root.string() << "\n";
            return 64;
        }
        for (auto it = fs::recursive_directory_iterator(root, fs::directory_options::skip_permission_denied, ec);
             it != fs::recursive_directory_iterator(); it.increment(ec)) {
            if (ec)
                break;
            if (it->is_regular_file(ec) && hasBvhExtension(it->path()))
                files.push_back(it->path());
        }
    }
    std::sort(files.begin(), files.end());
    files.erase(std::unique(files.begin(), files.end()), files.end());
    if (limit >= 0 && std::size_t(limit) < files.size())
        files.resize(std::size_t(limit));
    if (files.empty()) {
        std::cerr << "bench_bvh: no .bvh files found\n";
        return 64;
    }

    // --- untimed warm-up pass: fills the page cache and keeps the bytes for the in-memory runs ------
    std::vector<std::string> bytes(files.size());
    std::size_t totalBytes = 0;
    for (std::size_t i = 0; i < files.size(); ++i) {
        auto r = ms::io::readFileBytes(files[i]);
        if (!r) {
            std::cerr << "bench_bvh: " << ms::toDisplayString(r.error()) << "\n";
            return 64;
        }
        bytes[i] = std::move(*r);
        totalBytes += bytes[i].size();
    }
    const double megabytes = double(totalBytes) / 1e6;

    // --- the methods -----------------------------------------------------------------------------
    volatile double sink = 0; // keeps the optimiser from dropping work
    std::size_t numericTokens = 0;
    std::vector<Method> methods;
    methods.push_back(Method { "ours_file", "ms::io::readBvh(path)", [&](std::size_t i, std::string& error) {
                                  auto clip = ms::io::readBvh(files[i]);
                                  if (!clip) {
                                      error = ms::toDisplayString(clip.error());
                                      return false;
                                  }
                                  sink = sink + clip->frameCount;
                                  return true;
                              } });
    methods.push_back(
        Method { "ours_memory", "ms::io::parseBvh(bytes in memory)", [&](std::size_t i, std::string& error) {
                    auto clip = ms::io::parseBvh(bytes[i], files[i]);
                    if (!clip) {
                        error = ms::toDisplayString(clip.error());
                        return false;
                    }
                    sink = sink + clip->frameCount;
                    return true;
                } });
    methods.push_back(Method { "assimp", "Assimp 5.2 Importer::ReadFile(path, 0), new importer per file",
        [&](std::size_t i, std::string& error) {
            Assimp::Importer importer; // one per file: reuse breaks BVH (pitfall 24)
            const aiScene* scene = importer.ReadFile(files[i].string(), 0);
            if (!scene) {
                error = files[i].string() + ": " + importer.GetErrorString();
                return false;
            }
            sink = sink + scene->mNumAnimations;
            return true;
        } });
    methods.push_back(Method {
        "ceiling", "std::from_chars loop over every token (bytes in memory)", [&](std::size_t i, std::string&) {
            std::size_t n = 0;
            sink = sink + tokenLoop(bytes[i], n);
            numericTokens += n;
            return true;
        } });
    methods.push_back(
        Method { "read_bytes", "ms::io::readFileBytes(path) only (I/O share)", [&](std::size_t i, std::string& error) {
                    auto r = ms::io::readFileBytes(files[i]);
                    if (!r) {
                        error = ms::toDisplayString(r.error());
                        return false;
                    }
                    sink = sink + double(r->size());
                    return true;
                } });
    if (!only.empty()) {
        const std::string list = "," + only + ",";
        std::vector<Method> kept;
        for (Method& m : methods)
            if (list.find("," + m.name + ",") != std::string::npos)
                kept.push_back(std::move(m));
        if (kept.empty()) {
            std::cerr << "bench_bvh: --only names none of ours_file, ours_memory, assimp, ceiling, read_bytes\n";
            return 64;
        }
        methods = std::move(kept);
    }

    // --- timed passes ----------------------------------------------------------------------------
    using Clock = std::chrono::steady_clock;
    for (int r = 0; r < repeat; ++r) {
        for (Method& m : methods) {
            m.failures = 0;
            numericTokens = 0;
            std::string error;
            const double c0 = threadCpuSeconds();
            const auto t0 = Clock::now();
            for (std::size_t i = 0; i < files.size(); ++i) {
                if (!m.run(i, error)) {
                    ++m.failures;
                    if (m.firstError.empty())
                        m.firstError = error;
                }
            }
            const auto t1 = Clock::now();
            const double c1 = threadCpuSeconds();
            m.seconds.push_back(std::chrono::duration<double>(t1 - t0).count());
            m.cpuSeconds.push_back(c1 - c0);
        }
    }

    // --- report ----------------------------------------------------------------------------------
    const Method* ourFile = nullptr;
    const Method* ourMemory = nullptr;
    const Method* assimp = nullptr;
    for (const Method& m : methods) {
        if (m.name == "ours_file")
            ourFile = &m;
        if (m.name == "ours_memory")
            ourMemory = &m;
        if (m.name == "assimp")
            assimp = &m;
    }
    auto rate = [&](const Method* m) { return m && m->median() > 0 ? megabytes / m->median() : 0.0; };
    auto cpuRate = [&](const Method* m) { return m && m->cpuMedian() > 0 ? megabytes / m->cpuMedian() : 0.0; };

    char date[64];
    const std::time_t now = std::time(nullptr);
    std::strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%S%z", std::localtime(&now));

    std::ostringstream table;
    table << "bench_bvh " << date << ": " << files.size() << " files, " << fmt("%.1f", megabytes) << " MB, median of "
          << repeat << " repeat" << (repeat > 1 ? "s" : "") << ", single thread\n";
    table << "  method        MB     wall s (median)   MB/s   cpu s (median)  MB/s by cpu  failures  what\n";
    for (const Method& m : methods) {
        char line[320];
        std::snprintf(line, sizeof line, "  %-12s %7.1f %14.3f %9.1f %14.3f %12.1f %9d  %s\n", m.name.c_str(),
            megabytes, m.median(), rate(&m), m.cpuMedian(), cpuRate(&m), m.failures, m.description.c_str());
        table << line;
    }
    if (assimp && rate(assimp) > 0) {
        if (ourFile)
            table << "  ratio ours_file / assimp   = " << fmt("%.2f", rate(ourFile) / rate(assimp)) << "x (by cpu time "
                  << fmt("%.2f", cpuRate(ourFile) / cpuRate(assimp)) << "x)\n";
        if (ourMemory)
            table << "  ratio ours_memory / assimp = " << fmt("%.2f", rate(ourMemory) / rate(assimp))
                  << "x (by cpu time " << fmt("%.2f", cpuRate(ourMemory) / cpuRate(assimp)) << "x)\n";
    }
    if (ourFile)
        table << "  target ours_file >= 200 MB/s: " << (rate(ourFile) >= 200 ? "met" : "NOT met") << "\n";
    if (ourFile && assimp && rate(assimp) > 0)
        table << "  target ours_file >= 5x assimp: " << (rate(ourFile) >= 5 * rate(assimp) ? "met" : "NOT met") << "\n";
    for (const Method& m : methods)
        if (!m.firstError.empty())
            table << "  first error (" << m.name << "): " << m.firstError << "\n";

    if (json) {
        std::cerr << table.str();
        std::ostringstream o;
        o << "{\"date\":" << jsonString(date) << ",\"files\":" << files.size() << ",\"bytes\":" << totalBytes
          << ",\"megabytes\":" << fmt("%.3f", megabytes) << ",\"repeat\":" << repeat << ",\"threads\":1"
          << ",\"methods\":[";
        for (std::size_t k = 0; k < methods.size(); ++k) {
            const Method& m = methods[k];
            o << (k ? "," : "") << "{\"name\":" << jsonString(m.name) << ",\"what\":" << jsonString(m.description)
              << ",\"seconds_median\":" << fmt("%.6f", m.median()) << ",\"mb_per_s\":" << fmt("%.2f", rate(&m))
              << ",\"cpu_seconds_median\":" << fmt("%.6f", m.cpuMedian())
              << ",\"mb_per_cpu_s\":" << fmt("%.2f", cpuRate(&m)) << ",\"seconds\":[";
            for (std::size_t r = 0; r < m.seconds.size(); ++r)
                o << (r ? "," : "") << fmt("%.6f", m.seconds[r]);
            o << "],\"cpu_seconds\":[";
            for (std::size_t r = 0; r < m.cpuSeconds.size(); ++r)
                o << (r ? "," : "") << fmt("%.6f", m.cpuSeconds[r]);
            o << "],\"failures\":" << m.failures << ",\"first_error\":" << jsonString(m.firstError) << "}";
        }
        o << "]";
        if (assimp && rate(assimp) > 0) {
            if (ourFile)
                o << ",\"ratio_ours_file_vs_assimp\":" << fmt("%.3f", rate(ourFile) / rate(assimp));
            if (ourMemory)
                o << ",\"ratio_ours_memory_vs_assimp\":" << fmt("%.3f", rate(ourMemory) / rate(assimp));
        }
        if (ourFile) {
            o << ",\"target_200_mb_per_s\":" << (rate(ourFile) >= 200 ? "true" : "false");
            if (assimp && rate(assimp) > 0)
                o << ",\"target_5x_assimp\":" << (rate(ourFile) >= 5 * rate(assimp) ? "true" : "false");
        }
        o << "}\n";
        std::cout << o.str();
    } else {
        std::cout << table.str();
    }

    for (const Method& m : methods)
        if ((m.name == "ours_file" || m.name == "ours_memory") && m.failures > 0)
            return 2;
    return 0;
}
