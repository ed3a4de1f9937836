// Assimp's readers run in a child process (fork), held to a memory and a time limit; only the parts of
// the scene the clip is built from come back, through a pipe, and the clip is built here, in the caller.
//
// Why: fuzzing Debian's Assimp 5.2 through our import (fuzz_assimp, docs/benchmarks.md) found faults
// inside the library that no caller can prevent: double frees after its FBX reader fails, Collada files
// of 14 KB that keep it busy for minutes, mesh readers that trust counts in the file. In the caller's
// process such a fault ended the studio or the command line. Now it is an error naming the file
// ("Assimp crashed while reading it (...)", "Assimp took longer than 60 s"), and the caller goes on.
//
// The child only runs Assimp and writes the scene; it never returns from this file (it leaves with
// _exit, so no destructor, atexit handler or leak check of the caller runs in it). Everything that
// interprets the file's content, including the decoding of what the child sent, runs in the caller,
// so a fuzzer still sees (and covers) all of our code.

#include "io/assimp_scene.h"

#include <assimp/Importer.hpp>
#include <assimp/scene.h>

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <limits>
#include <memory>
#include <new>
#include <string>
#include <type_traits>
#include <unordered_set>
#include <vector>

// Under a sanitizer runtime (the fuzz and asan builds) its death callback belongs to the caller (libFuzzer
// saves the input there): the child must not run it. Weak, so that plain builds need no runtime.
extern "C" void __sanitizer_set_death_callback(void (*callback)(void)) __attribute__((weak));

namespace ms::io::detail {

namespace {

constexpr std::uint32_t kMagic = 0x4d534153; // "MSAS"
constexpr std::uint8_t kSceneTag = 1;
constexpr std::uint8_t kErrorTag = 2;

// ---- child side: buffered writes to the pipe ----------------------------------------------------

class PipeWriter
{
public:
    explicit PipeWriter(int fd)
        : m_fd(fd)
    {
        m_buffer.reserve(1 << 16);
    }
    void bytes(const void* data, std::size_t n)
    {
        const char* p = static_cast<const char*>(data);
        if (m_buffer.size() + n > (1 << 16))
            flush();
        if (n > (1 << 16)) {
            writeAll(p, n);
            return;
        }
        m_buffer.insert(m_buffer.end(), p, p + n);
    }
    template <class T> void pod(T v) { bytes(&v, sizeof v); }
    void u32(std::uint64_t v) { pod(std::uint32_t(std::min<std::uint64_t>(v, 0xffffffffu))); }
    void str(const char* s, std::size_t n)
    {
        u32(n);
        bytes(s, n);
    }
    void str(const aiString& s) { str(s.C_Str(), std::min<std::size_t>(s.length, MAXLEN - 1)); }
    void flush()
    {
        writeAll(m_buffer.data(), m_buffer.size());
        m_buffer.clear();
    }

private:
    void writeAll(const char* p, std::size_t n)
    {
        while (n > 0) {
            const ssize_t w = ::write(m_fd, p, n);
            if (w < 0 && errno == EINTR)
                continue;
            if (w <= 0)
                ::_exit(3); // the caller has gone or stopped reading
            p += w;
            n -= std::size_t(w);
        }
    }
    int m_fd;
    std::vector<char> m_buffer;
};

// What clipFromScene reads of a scene, nothing more: the node tree (names, transforms, whether a node
// holds meshes), mesh bone names, camera and light names, the chosen animation's keys (the others by
// name only, for the warning that says there are several) and the FBX UnitScaleFactor.
void writeScene(PipeWriter& w, const aiScene& scene, int animationIndex)
{
    w.pod(kMagic);
    w.pod(kSceneTag);
    double unitScale = std::numeric_limits<double>::quiet_NaN();
    if (scene.mMetaData) {
        double d = 0;
        float f = 0;
        if (scene.mMetaData->Get("UnitScaleFactor", d))
            unitScale = d;
        else if (scene.mMetaData->Get("UnitScaleFactor", f))
            unitScale = f;
    }
    w.pod(unitScale);

    const unsigned meshes = scene.mMeshes ? scene.mNumMeshes : 0;
    w.u32(meshes);
    for (unsigned m = 0; m < meshes; ++m) {
        const aiMesh* mesh = scene.mMeshes[m];
        const unsigned bones = mesh && mesh->mBones ? mesh->mNumBones : 0;
        w.u32(bones);
        for (unsigned b = 0; b < bones; ++b)
            w.str(mesh->mBones[b] ? mesh->mBones[b]->mName : aiString());
    }
    const unsigned cameras = scene.mCameras ? scene.mNumCameras : 0;
    w.u32(cameras);
    for (unsigned i = 0; i < cameras; ++i)
        w.str(scene.mCameras[i] ? scene.mCameras[i]->mName : aiString());
    const unsigned lights = scene.mLights ? scene.mNumLights : 0;
    w.u32(lights);
    for (unsigned i = 0; i < lights; ++i)
        w.str(scene.mLights[i] ? scene.mLights[i]->mName : aiString());

    // Nodes in depth-first order, each followed by its children; a node met twice (a malformed scene may
    // share or loop nodes) is left out the second time, as buildTree would.
    w.pod(std::uint8_t(scene.mRootNode != nullptr));
    if (scene.mRootNode) {
        std::unordered_set<const aiNode*> seen { scene.mRootNode };
        std::vector<const aiNode*> stack { scene.mRootNode };
        std::vector<const aiNode*> kids;
        while (!stack.empty()) {
            const aiNode* node = stack.back();
            stack.pop_back();
            kids.clear();
            for (unsigned i = 0; node->mChildren && i < node->mNumChildren; ++i)
                if (node->mChildren[i] && seen.insert(node->mChildren[i]).second)
                    kids.push_back(node->mChildren[i]);
            w.str(node->mName);
            for (unsigned r = 0; r < 4; ++r)
                for (unsigned c = 0; c < 4; ++c)
                    w.pod(float(node->mTransformation[r][c]));
            w.u32(node->mMeshes ? node->mNumMeshes : 0);
            std::string channels; // the channel order our exporter leaves in a node's metadata
            if (node->mMetaData) {
                aiString s;
                if (node->mMetaData->Get(kChannelOrderKey, s))
                    channels = s.C_Str();
            }
            w.str(channels.data(), channels.size());
            w.u32(kids.size());
            for (auto it = kids.rbegin(); it != kids.rend(); ++it)
                stack.push_back(*it);
        }
    }

    const unsigned animations = scene.mAnimations ? scene.mNumAnimations : 0;
    w.u32(animations);
    for (unsigned a = 0; a < animations; ++a) {
        const aiAnimation* anim = scene.mAnimations[a];
        const bool chosen = int(a) == animationIndex && anim;
        w.pod(std::uint8_t(anim != nullptr));
        if (!anim)
            continue;
        w.str(anim->mName);
        w.pod(anim->mDuration);
        w.pod(anim->mTicksPerSecond);
        const unsigned channels = chosen && anim->mChannels ? anim->mNumChannels : 0;
        w.u32(channels);
        for (unsigned c = 0; c < channels; ++c) {
            const aiNodeAnim* ch = anim->mChannels[c];
            w.pod(std::uint8_t(ch != nullptr));
            if (!ch)
                continue;
            w.str(ch->mNodeName);
            const unsigned np = ch->mPositionKeys ? ch->mNumPositionKeys : 0;
            w.u32(np);
            for (unsigned k = 0; k < np; ++k) {
                w.pod(ch->mPositionKeys[k].mTime);
                w.bytes(&ch->mPositionKeys[k].mValue, sizeof(aiVector3D));
            }
            const unsigned nr = ch->mRotationKeys ? ch->mNumRotationKeys : 0;
            w.u32(nr);
            for (unsigned k = 0; k < nr; ++k) {
                const aiQuaternion& q = ch->mRotationKeys[k].mValue;
                w.pod(ch->mRotationKeys[k].mTime);
                const float wxyz[4] = { q.w, q.x, q.y, q.z };
                w.bytes(wxyz, sizeof wxyz);
            }
            const unsigned ns = ch->mScalingKeys ? ch->mNumScalingKeys : 0;
            w.u32(ns);
            for (unsigned k = 0; k < ns; ++k) {
                w.pod(ch->mScalingKeys[k].mTime);
                w.bytes(&ch->mScalingKeys[k].mValue, sizeof(aiVector3D));
            }
        }
    }
    w.flush();
}

void writeError(PipeWriter& w, const std::string& message)
{
    w.pod(kMagic);
    w.pod(kErrorTag);
    w.str(message.data(), std::min<std::size_t>(message.size(), 4096));
    w.flush();
}

// Virtual memory the process already has (the limit is set on top of it: a sanitizer runtime reserves
// terabytes of address space before main).
std::uint64_t currentAddressSpace()
{
    std::FILE* f = std::fopen("/proc/self/statm", "r");
    if (!f)
        return 0;
    unsigned long long pages = 0;
    if (std::fscanf(f, "%llu", &pages) != 1)
        pages = 0;
    std::fclose(f);
    return std::uint64_t(pages) * std::uint64_t(::sysconf(_SC_PAGESIZE));
}

[[noreturn]] void runChild(const std::function<const aiScene*(Assimp::Importer&, std::string&)>& read,
    int animationIndex, const ContainmentLimits& limits, int out, int err)
{
    if (&__sanitizer_set_death_callback)
        __sanitizer_set_death_callback(nullptr);
    for (int sig : { SIGABRT, SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGXCPU, SIGPIPE, SIGINT, SIGTERM, SIGALRM })
        ::signal(sig, SIG_DFL);
    const int devnull = ::open("/dev/null", O_RDWR);
    if (devnull >= 0) {
        ::dup2(devnull, STDIN_FILENO);
        ::dup2(devnull, STDOUT_FILENO);
    }
    ::dup2(err, STDERR_FILENO);
    // Only the pipe to the caller stays open (as fd 3): the child must not hold other descriptors of the
    // caller, such as the pipes of an import another thread started at the same moment, whose reader
    // would otherwise wait for this child's end to see its own end of file.
    if (out != 3) {
        ::dup2(out, 3);
        out = 3;
    }
    ::close_range(4, ~0u, 0);

    rlimit cpu {};
    cpu.rlim_cur = rlim_t(std::max(1.0, std::ceil(limits.seconds)));
    cpu.rlim_max = cpu.rlim_cur + 1;
    ::setrlimit(RLIMIT_CPU, &cpu);
    if (limits.memoryBytes > 0) {
        rlimit as {};
        as.rlim_cur = as.rlim_max = rlim_t(currentAddressSpace() + limits.memoryBytes);
        ::setrlimit(RLIMIT_AS, &as);
    }
    rlimit core {}; // a crash in Assimp is reported, not dumped
    ::setrlimit(RLIMIT_CORE, &core);

    PipeWriter w(out);
    try {
        Assimp::Importer* importer = new Assimp::Importer(); // never destroyed: the child ends with _exit
        std::string why;
        const aiScene* scene = read(*importer, why);
        if (scene)
            writeScene(w, *scene, animationIndex);
        else
            writeError(w, why.empty() ? std::string("unknown error") : why);
    } catch (const std::bad_alloc&) {
        writeError(w, "out of memory");
    } catch (const std::exception& e) {
        writeError(w, e.what());
    }
    ::_exit(0);
}

// ---- caller side ---------------------------------------------------------------------------------

class Reader
{
public:
    explicit Reader(const std::string& bytes)
        : m_p(bytes.data())
        , m_end(bytes.data() + bytes.size())
    { }
    bool ok() const { return m_ok; }
    std::size_t left() const { return std::size_t(m_end - m_p); }
    void bytes(void* out, std::size_t n)
    {
        if (!m_ok || left() < n) {
            m_ok = false;
            std::memset(out, 0, n);
            return;
        }
        std::memcpy(out, m_p, n);
        m_p += n;
    }
    template <class T> T pod()
    {
        T v {};
        bytes(&v, sizeof v);
        return v;
    }
    // A count of items of at least `itemSize` bytes each: never more than the bytes left could hold.
    unsigned count(std::size_t itemSize)
    {
        const std::uint32_t n = pod<std::uint32_t>();
        if (itemSize > 0 && n > left() / itemSize) {
            m_ok = false;
            return 0;
        }
        return n;
    }
    std::string str()
    {
        const unsigned n = count(1);
        std::string s(n, '\0');
        bytes(s.data(), n);
        return s;
    }
    aiString aistr()
    {
        const std::string s = str();
        aiString out;
        out.Set(s.substr(0, MAXLEN - 1));
        return out;
    }

private:
    const char* m_p;
    const char* m_end;
    bool m_ok = true;
};

template <class Key> Key* readKeys(Reader& r, unsigned& n, bool quaternion)
{
    n = r.count(sizeof(double) + (quaternion ? 16 : 12));
    if (n == 0)
        return nullptr;
    Key* keys = new Key[n];
    for (unsigned k = 0; k < n; ++k) {
        keys[k].mTime = r.pod<double>();
        if constexpr (std::is_same_v<Key, aiQuatKey>) {
            float wxyz[4];
            r.bytes(wxyz, sizeof wxyz);
            keys[k].mValue = aiQuaternion(wxyz[0], wxyz[1], wxyz[2], wxyz[3]);
        } else {
            r.bytes(&keys[k].mValue, sizeof(aiVector3D));
        }
    }
    return keys;
}

} // namespace

Result<std::unique_ptr<aiScene>> decodeScene(const std::string& bytes)
{
    Reader r(bytes);
    const Error damaged = makeError(Error::Kind::Parse, "the scene Assimp read came back damaged");
    if (r.pod<std::uint32_t>() != kMagic)
        return damaged;
    const auto tag = r.pod<std::uint8_t>();
    if (tag == kErrorTag) {
        const std::string why = r.str();
        if (!r.ok())
            return damaged;
        return makeError(Error::Kind::Parse, why);
    }
    if (tag != kSceneTag)
        return damaged;

    auto scene = std::make_unique<aiScene>();
    const double unitScale = r.pod<double>();
    if (std::isfinite(unitScale) && unitScale > 0) {
        scene->mMetaData = aiMetadata::Alloc(1);
        scene->mMetaData->Set(0, "UnitScaleFactor", unitScale);
    }

    const unsigned meshes = r.count(4);
    if (meshes > 0) {
        scene->mMeshes = new aiMesh*[meshes]();
        for (unsigned m = 0; m < meshes && r.ok(); ++m) {
            aiMesh* mesh = scene->mMeshes[m] = new aiMesh();
            ++scene->mNumMeshes;
            const unsigned bones = r.count(4);
            if (bones == 0)
                continue;
            mesh->mBones = new aiBone*[bones]();
            for (unsigned b = 0; b < bones && r.ok(); ++b) {
                mesh->mBones[b] = new aiBone();
                mesh->mBones[b]->mName = r.aistr();
                ++mesh->mNumBones;
            }
        }
    }
    const unsigned cameras = r.count(4);
    if (cameras > 0) {
        scene->mCameras = new aiCamera*[cameras]();
        for (unsigned i = 0; i < cameras && r.ok(); ++i) {
            scene->mCameras[i] = new aiCamera();
            scene->mCameras[i]->mName = r.aistr();
            ++scene->mNumCameras;
        }
    }
    const unsigned lights = r.count(4);
    if (lights > 0) {
        scene->mLights = new aiLight*[lights]();
        for (unsigned i = 0; i < lights && r.ok(); ++i) {
            scene->mLights[i] = new aiLight();
            scene->mLights[i]->mName = r.aistr();
            ++scene->mNumLights;
        }
    }

    if (r.pod<std::uint8_t>() && r.ok()) {
        // Each node: name, 16 floats, mesh count, channel order, child count; then its children.
        struct Open {
            aiNode* node;
            unsigned missing;
        };
        std::vector<Open> open;
        const auto readNode = [&](aiNode* parent) {
            auto* node = new aiNode();
            node->mName = r.aistr();
            for (unsigned row = 0; row < 4; ++row)
                for (unsigned c = 0; c < 4; ++c)
                    node->mTransformation[row][c] = r.pod<float>();
            if (const unsigned holds = std::min(r.count(0), 1u)) { // only "holds a mesh" is used
                node->mMeshes = new unsigned[holds]();
                node->mNumMeshes = holds;
            }
            const std::string channels = r.str();
            if (!channels.empty()) {
                node->mMetaData = aiMetadata::Alloc(1);
                node->mMetaData->Set(0, kChannelOrderKey, aiString(channels));
            }
            const unsigned children = r.count(16 * 4 + 12);
            node->mParent = parent;
            if (parent)
                parent->mChildren[parent->mNumChildren++] = node;
            if (children > 0) {
                node->mChildren = new aiNode*[children]();
                open.push_back({ node, children });
            }
            return node;
        };
        scene->mRootNode = readNode(nullptr);
        while (!open.empty() && r.ok()) {
            if (open.back().missing == 0) {
                open.pop_back();
                continue;
            }
            --open.back().missing;
            readNode(open.back().node);
        }
    }

    const unsigned animations = r.count(1);
    if (animations > 0) {
        scene->mAnimations = new aiAnimation*[animations]();
        for (unsigned a = 0; a < animations && r.ok(); ++a) {
            ++scene->mNumAnimations;
            if (!r.pod<std::uint8_t>())
                continue;
            aiAnimation* anim = scene->mAnimations[a] = new aiAnimation();
            anim->mName = r.aistr();
            anim->mDuration = r.pod<double>();
            anim->mTicksPerSecond = r.pod<double>();
            const unsigned channels = r.count(1);
            if (channels == 0)
                continue;
            anim->mChannels = new aiNodeAnim*[channels]();
            for (unsigned c = 0; c < channels && r.ok(); ++c) {
                ++anim->mNumChannels;
                if (!r.pod<std::uint8_t>())
                    continue;
                aiNodeAnim* ch = anim->mChannels[c] = new aiNodeAnim();
                ch->mNodeName = r.aistr();
                ch->mPositionKeys = readKeys<aiVectorKey>(r, ch->mNumPositionKeys, false);
                ch->mRotationKeys = readKeys<aiQuatKey>(r, ch->mNumRotationKeys, true);
                ch->mScalingKeys = readKeys<aiVectorKey>(r, ch->mNumScalingKeys, false);
            }
        }
    }
    if (!r.ok() || r.left() != 0)
        return damaged;
    return scene;
}

namespace {

std::string signalName(int sig)
{
    switch (sig) {
    case SIGABRT: return "SIGABRT";
    case SIGSEGV: return "SIGSEGV";
    case SIGBUS: return "SIGBUS";
    case SIGFPE: return "SIGFPE";
    case SIGILL: return "SIGILL";
    case SIGKILL: return "SIGKILL";
    case SIGXCPU: return "SIGXCPU";
    default: return "signal " + std::to_string(sig);
    }
}

// The first line the child wrote to stderr (glibc's "free(): double free detected in tcache 2", a
// sanitizer's report), printable and short, to go into the message.
std::string firstLine(const std::string& text)
{
    std::string line;
    for (std::size_t i = 0; i < text.size(); ++i) {
        const unsigned char c = static_cast<unsigned char>(text[i]);
        if (c == '\n') {
            if (line.find_first_not_of(" \t=") != std::string::npos)
                break;
            line.clear();
            continue;
        }
        if (line.size() < 160)
            line += c >= 0x20 && c < 0x7f ? char(c) : '?';
    }
    // "==1234==ERROR: AddressSanitizer: attempting double-free ..." -> "AddressSanitizer: ..."
    const std::size_t at = line.find("ERROR: ");
    if (line.rfind("==", 0) == 0 && at != std::string::npos)
        line = line.substr(at + 7);
    const std::size_t first = line.find_first_not_of(" \t");
    return first == std::string::npos ? std::string() : line.substr(first);
}

std::string secondsText(double s)
{
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", s);
    return buf;
}

} // namespace

Result<std::string> runContained(const std::function<const aiScene*(Assimp::Importer&, std::string&)>& read,
    int animationIndex, const ContainmentLimits& limits)
{
    int out[2], err[2];
    if (::pipe2(out, O_CLOEXEC) != 0)
        return makeError(Error::Kind::Io, std::string("cannot start the import: ") + std::strerror(errno));
    if (::pipe2(err, O_CLOEXEC) != 0) {
        ::close(out[0]);
        ::close(out[1]);
        return makeError(Error::Kind::Io, std::string("cannot start the import: ") + std::strerror(errno));
    }
    std::fflush(nullptr); // nothing buffered in the caller's streams is written twice
    const pid_t pid = ::fork();
    if (pid < 0) {
        const int e = errno;
        for (int fd : { out[0], out[1], err[0], err[1] })
            ::close(fd);
        return makeError(Error::Kind::Io, std::string("cannot start the import: ") + std::strerror(e));
    }
    if (pid == 0) {
        ::close(out[0]);
        ::close(err[0]);
        runChild(read, animationIndex, limits, out[1], err[1]);
    }
    ::close(out[1]);
    ::close(err[1]);

    // Read both pipes until the child closes them or the wall-clock limit passes (a child stuck in a
    // lock, or sleeping, uses no CPU time, so RLIMIT_CPU alone would not end it).
    using Clock = std::chrono::steady_clock;
    const double wallLimit = limits.seconds * 2 + 1;
    const auto deadline = Clock::now() + std::chrono::duration<double>(wallLimit);
    std::string payload, diagnostics;
    bool timedOut = false, tooLarge = false;
    pollfd fds[2] = { { out[0], POLLIN, 0 }, { err[0], POLLIN, 0 } };
    int openFds = 2;
    char buffer[1 << 16];
    while (openFds > 0) {
        const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
        if (left <= 0) {
            timedOut = true;
            break;
        }
        const int ready = ::poll(fds, 2, int(std::min<long long>(left, 1000)));
        if (ready < 0 && errno == EINTR)
            continue;
        if (ready < 0)
            break;
        for (pollfd& p : fds) {
            if (p.fd < 0 || !(p.revents & (POLLIN | POLLHUP | POLLERR)))
                continue;
            const ssize_t n = ::read(p.fd, buffer, sizeof buffer);
            if (n < 0 && errno == EINTR)
                continue;
            if (n <= 0) {
                ::close(p.fd);
                p.fd = -1;
                --openFds;
                continue;
            }
            std::string& to = p.fd == out[0] ? payload : diagnostics;
            if (&to == &diagnostics && diagnostics.size() > (1 << 16))
                continue;
            to.append(buffer, std::size_t(n));
            if (payload.size() > limits.memoryBytes + (std::uint64_t(1) << 20) && limits.memoryBytes > 0) {
                tooLarge = true;
                openFds = 0;
                break;
            }
        }
    }
    if (timedOut || tooLarge)
        ::kill(pid, SIGKILL);
    for (pollfd& p : fds)
        if (p.fd >= 0)
            ::close(p.fd);
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) { }

    if (timedOut)
        return makeError(Error::Kind::Parse,
            "Assimp took longer than " + secondsText(wallLimit) + " s on it and was stopped (file damaged?)");
    if (tooLarge)
        return makeError(Error::Kind::Unsupported, "Assimp made a scene larger than the memory limit of the import");
    if (WIFSIGNALED(status)) {
        const int sig = WTERMSIG(status);
        if (sig == SIGXCPU || sig == SIGKILL)
            return makeError(Error::Kind::Parse,
                "Assimp used more than " + secondsText(limits.seconds) + " s of CPU time on it and was stopped");
        const std::string why = firstLine(diagnostics);
        return makeError(Error::Kind::Parse,
            "Assimp crashed while reading it (" + signalName(sig) + (why.empty() ? "" : ": " + why)
                + "); the file is probably damaged");
    }
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        const std::string why = firstLine(diagnostics);
        return makeError(Error::Kind::Parse,
            "Assimp failed inside the library while reading it (exit status "
                + std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + (why.empty() ? "" : ": " + why)
                + "); the file is probably damaged");
    }
    return payload;
}

ContainmentLimits defaultLimits(std::uint64_t fileBytes)
{
    ContainmentLimits limits;
    const double mb = double(fileBytes) / 1e6;
    limits.seconds = 60.0 + mb; // the largest FBX files take Assimp seconds; 60 s is far past any sample
    limits.memoryBytes = (std::uint64_t(4) << 30) + 16 * fileBytes;
    return limits;
}

} // namespace ms::io::detail
