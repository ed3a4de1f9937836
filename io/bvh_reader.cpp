// BVH reader: a hand-written cursor over the whole file in memory. The hierarchy is parsed by
// recursive descent (depth-limited); the motion block, which is nearly all of the bytes, by one
// tight loop of std::from_chars that checks the value count of every line.

#include "io/bvh.h"
#include "io/file_io.h"
#include "io/limits.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <unordered_set>

namespace ms::io {

namespace {

inline bool isBlank(char c)
{
    return c == ' ' || c == '\t' || c == '\v' || c == '\f';
}
inline bool isNewline(char c)
{
    return c == '\n' || c == '\r';
}
inline bool isSpace(char c)
{
    return isBlank(c) || isNewline(c);
}

bool equalsIgnoreCase(std::string_view a, std::string_view b)
{
    if (a.size() != b.size())
        return false;
    for (std::size_t i = 0; i < a.size(); ++i) {
        char x = a[i], y = b[i];
        if (x >= 'A' && x <= 'Z')
            x = char(x - 'A' + 'a');
        if (y >= 'A' && y <= 'Z')
            y = char(y - 'A' + 'a');
        if (x != y)
            return false;
    }
    return true;
}

// What a token looks like in a message: 'name', "end of file", or a truncated 'long...'.
std::string describe(std::string_view token)
{
    if (token.empty())
        return "end of file";
    std::string shown(token.substr(0, 24));
    for (char& c : shown)
        if (static_cast<unsigned char>(c) < 32 || static_cast<unsigned char>(c) >= 127) // no raw bytes in messages
            c = '?';
    return "'" + shown + (token.size() > 24 ? "...'" : "'");
}

class Parser
{
public:
    Parser(std::string_view text, const std::filesystem::path& name, const BvhReadOptions& options)
        : m_p(text.data())
        , m_end(text.data() + text.size())
        , m_name(name)
        , m_options(options)
    {
        if (text.size() >= 3 && std::string_view(m_p, 3) == "\xEF\xBB\xBF")
            m_p += 3; // UTF-8 BOM from Windows editors
        m_lineStart = m_p;
    }

    Result<Clip> run();

private:
    // --- cursor ---------------------------------------------------------------------------------
    void newline()
    {
        // '\r\n' counts as one line end, a lone '\r' (old Mac tools) as one too.
        if (*m_p == '\r' && m_p + 1 < m_end && m_p[1] == '\n')
            ++m_p;
        ++m_p;
        ++m_line;
        m_lineStart = m_p;
    }
    void skipSpace()
    {
        while (m_p < m_end && isSpace(*m_p)) {
            if (isNewline(*m_p))
                newline();
            else
                ++m_p;
        }
    }
    void skipBlanks()
    {
        while (m_p < m_end && isBlank(*m_p))
            ++m_p;
    }
    int column() const { return int(m_p - m_lineStart) + 1; }
    std::string_view peekToken()
    {
        skipSpace();
        const char* q = m_p;
        while (q < m_end && !isSpace(*q))
            ++q;
        return { m_p, std::size_t(q - m_p) };
    }
    std::string_view takeToken()
    {
        std::string_view t = peekToken();
        m_p += t.size();
        return t;
    }
    // The rest of the current line, trimmed (joint names may hold spaces).
    std::string_view restOfLine()
    {
        skipBlanks();
        const char* q = m_p;
        while (q < m_end && !isNewline(*q))
            ++q;
        const char* e = q;
        while (e > m_p && isBlank(e[-1]))
            --e;
        std::string_view s(m_p, std::size_t(e - m_p));
        m_p = q;
        return s;
    }

    Error errorHere(std::string message) const
    {
        return makeError(Error::Kind::Parse, std::move(message), m_name, m_line, column());
    }
    // "expected X, found Y" at the start of the next token.
    Error expected(std::string_view what)
    {
        const std::string_view found = peekToken();
        return errorHere("expected " + std::string(what) + ", found " + describe(found));
    }
    bool takeKeyword(std::string_view keyword)
    {
        if (!equalsIgnoreCase(peekToken(), keyword))
            return false;
        m_p += keyword.size();
        return true;
    }

    // A finite number at the cursor, which must stand alone as a token. Sets `error` on failure.
    // `limited`: also within +-limits::kMaxClipValue (offsets and channel values, not the frame time).
    bool number(double& out, std::optional<Error>& error, std::string_view what, bool limited = true)
    {
        const char* start = m_p;
        if (m_p < m_end && *m_p == '+' && m_p + 1 < m_end && !isSpace(m_p[1]))
            ++m_p; // from_chars refuses a leading '+', some writers emit it
        const auto [ptr, ec] = std::from_chars(m_p, m_end, out);
        if (ec == std::errc::result_out_of_range) {
            m_p = start;
            error = errorHere("expected " + std::string(what) + ", found " + describe(peekToken()) + " (out of range)");
            return false;
        }
        if (ec != std::errc() || (ptr < m_end && !isSpace(*ptr))) {
            m_p = start;
            error = expected(what);
            return false;
        }
        if (!std::isfinite(out)) {
            m_p = start;
            error = errorHere("expected " + std::string(what) + " (a finite number), found " + describe(peekToken()));
            return false;
        }
        if (limited && std::abs(out) > limits::kMaxClipValue) {
            m_p = start;
            error = errorHere("expected " + std::string(what) + ", found "
                + std::string(start, std::size_t(std::min<std::ptrdiff_t>(ptr - start, 24)))
                + ", beyond +-1e8: no motion holds that");
            return false;
        }
        m_p = ptr;
        return true;
    }

    // --- grammar --------------------------------------------------------------------------------
    std::optional<Error> parseJoint(int parent, bool endSite, int depth);
    std::optional<Error> parseOffset(Eigen::Vector3d& offset);
    std::optional<Error> parseChannels(Joint& joint);
    std::optional<Error> parseMotion(Clip& clip);

    const char* m_p;
    const char* m_end;
    const char* m_lineStart;
    int m_line = 1;
    const std::filesystem::path& m_name;
    const BvhReadOptions& m_options;
    Skeleton m_skeleton;
    std::unordered_set<std::string_view> m_names; // joint names read so far (views into the text)
    std::vector<std::string> m_warnings;
};

std::optional<Error> Parser::parseOffset(Eigen::Vector3d& offset)
{
    std::optional<Error> error;
    for (int i = 0; i < 3; ++i) {
        skipSpace();
        if (!number(offset[i], error, "an OFFSET value"))
            return error;
    }
    return std::nullopt;
}

std::optional<Error> Parser::parseChannels(Joint& joint)
{
    skipSpace();
    const int line = m_line, col = column();
    const std::string_view countToken = takeToken();
    int count = -1;
    const auto [ptr, ec] = std::from_chars(countToken.data(), countToken.data() + countToken.size(), count);
    if (ec != std::errc() || ptr != countToken.data() + countToken.size() || count < 0)
        return makeError(
            Error::Kind::Parse, "expected a channel count, found " + describe(countToken), m_name, line, col);
    if (count > 6)
        return makeError(Error::Kind::Parse,
            "expected at most 6 channels, found " + std::to_string(count) + " on joint '" + joint.name + "'", m_name,
            line, col);
    bool seen[6] = { false, false, false, false, false, false };
    for (int i = 0; i < count; ++i) {
        skipSpace();
        const int cline = m_line, ccol = column();
        const std::string_view name = peekToken();
        const auto channel = channelFromName(name);
        if (!channel)
            return expected("a channel name (Xposition ... Zrotation)");
        if (seen[int(*channel)])
            return makeError(Error::Kind::Parse,
                "channel " + std::string(name) + " listed twice on joint '" + joint.name + "'", m_name, cline, ccol);
        seen[int(*channel)] = true;
        m_p += name.size();
        joint.channels.push_back(*channel);
    }
    return std::nullopt;
}

std::optional<Error> Parser::parseJoint(int parent, bool endSite, int depth)
{
    if (depth > m_options.maxDepth)
        return errorHere("hierarchy nested deeper than " + std::to_string(m_options.maxDepth) + " joints");

    Joint joint;
    joint.parent = parent;
    joint.isEndSite = endSite;
    // A name is the rest of the line: it may contain spaces, ':' and '.'. Some writers put the brace
    // on the same line ("JOINT Hips {"); take it off the name.
    std::string_view name = restOfLine();
    bool braceOnLine = false;
    if (!name.empty() && name.back() == '{') {
        braceOnLine = true;
        name.remove_suffix(1);
        while (!name.empty() && isBlank(name.back()))
            name.remove_suffix(1);
        if (!name.empty() && name.back() == '{')
            return errorHere(
                "expected one '{' after the name of joint '" + std::string(name.substr(0, name.size() - 1)) + "'");
    }
    if (name.empty() && !endSite)
        return errorHere("expected a joint name");
    joint.name = std::string(name);
    if (!braceOnLine && !takeKeyword("{"))
        return expected("'{'");

    const int index = m_skeleton.size();
    // One hash lookup per joint (a scan of the joints read so far made wide skeletons quadratic).
    if (!endSite && !m_names.insert(name).second)
        m_warnings.push_back("joint name '" + joint.name + "' is used twice; channels are bound by position");
    m_skeleton.joints.push_back(joint);

    bool haveOffset = false, haveChannels = false;
    for (;;) {
        const std::string_view token = peekToken();
        if (token.empty())
            return expected("'}' closing joint '" + m_skeleton.joints[index].name + "'");
        if (token == "}") {
            m_p += 1;
            break;
        }
        if (equalsIgnoreCase(token, "OFFSET")) {
            if (haveOffset)
                return errorHere("second OFFSET in joint '" + m_skeleton.joints[index].name + "'");
            m_p += token.size();
            haveOffset = true;
            Eigen::Vector3d offset;
            if (auto e = parseOffset(offset))
                return e;
            m_skeleton.joints[index].offset = offset;
        } else if (equalsIgnoreCase(token, "CHANNELS") && !endSite) {
            if (haveChannels)
                return errorHere("second CHANNELS in joint '" + m_skeleton.joints[index].name + "'");
            m_p += token.size();
            haveChannels = true;
            Joint& self = m_skeleton.joints[index];
            if (auto e = parseChannels(self))
                return e;
        } else if (equalsIgnoreCase(token, "JOINT") && !endSite) {
            m_p += token.size();
            if (auto e = parseJoint(index, false, depth + 1))
                return e;
        } else if (equalsIgnoreCase(token, "End") && !endSite) {
            m_p += token.size();
            if (!takeKeyword("Site"))
                return expected("'Site' after 'End'");
            if (auto e = parseJoint(index, true, depth + 1))
                return e;
        } else {
            return expected(endSite ? "OFFSET or '}' in End Site" : "OFFSET, CHANNELS, JOINT, End Site or '}'");
        }
    }
    if (!haveOffset)
        return errorHere("joint '" + m_skeleton.joints[index].name + "' has no OFFSET");
    return std::nullopt;
}

std::optional<Error> Parser::parseMotion(Clip& clip)
{
    // "Frames:" and "Frame Time:" also appear with the colon as its own token.
    skipSpace();
    if (!takeKeyword("Frames:")) {
        if (!takeKeyword("Frames"))
            return expected("'Frames:'");
        if (!takeKeyword(":"))
            return expected("':' after 'Frames'");
    }
    skipSpace();
    const int framesLine = m_line, framesCol = column();
    const std::string_view framesToken = takeToken();
    std::int64_t declared = -1;
    {
        const auto [ptr, ec] = std::from_chars(framesToken.data(), framesToken.data() + framesToken.size(), declared);
        if (ec != std::errc() || ptr != framesToken.data() + framesToken.size() || declared < 0)
            return makeError(Error::Kind::Parse, "expected a frame count, found " + describe(framesToken), m_name,
                framesLine, framesCol);
    }
    if (!takeKeyword("Frame"))
        return expected("'Frame Time:'");
    if (!takeKeyword("Time:")) {
        if (!takeKeyword("Time"))
            return expected("'Time:' after 'Frame'");
        if (!takeKeyword(":"))
            return expected("':' after 'Frame Time'");
    }
    skipSpace();
    double frameTime = 0;
    std::optional<Error> error;
    const int timeLine = m_line, timeCol = column();
    const std::string_view timeToken = peekToken();
    if (!number(frameTime, error, "a frame time in seconds", false))
        return error;
    if (frameTime < 0)
        return makeError(Error::Kind::Parse, "Frame Time must be positive, found " + std::string(timeToken), m_name,
            timeLine, timeCol);
    // Nothing records motion at under one frame per second; such a value is milliseconds written as
    // seconds (8.3333 for 120 fps) or garbage, and resampling it would build hundreds of frames for
    // every frame in the file.
    if (frameTime > kMaxFrameTime)
        return makeError(Error::Kind::Parse,
            "Frame Time " + std::string(timeToken)
                + " s is longer than 1 s (under 1 fps); BVH frame times are in seconds, e.g. "
                + "0.0083333 for 120 fps",
            m_name, timeLine, timeCol);
    if (frameTime > 0 && frameTime < limits::kMinFrameTime)
        return makeError(Error::Kind::Parse,
            "Frame Time " + std::string(timeToken) + " s is shorter than 0.0001 s (over 10,000 fps); BVH frame "
                + "times are in seconds, e.g. 0.0083333 for 120 fps",
            m_name, timeLine, timeCol);
    if (frameTime == 0) {
        m_warnings.push_back("Frame Time is " + std::to_string(frameTime) + "; assumed "
            + std::to_string(1.0 / m_options.fallbackFrameTime) + " fps");
        frameTime = m_options.fallbackFrameTime;
    }
    clip.frameTime = frameTime;

    const int channels = m_skeleton.channelCount();
    // The declared count is not trusted for allocation: every value takes at least two bytes.
    const std::size_t remaining = std::size_t(m_end - m_p);
    const std::size_t plausible = channels > 0 ? remaining / (2 * std::size_t(channels)) + 1 : 0;
    // Every frame costs a transform per joint (end sites included) whatever the file holds, so the
    // product is capped before anything is allocated from it.
    // A skeleton without channels has no data lines, so nothing in the file backs its frame count.
    constexpr std::int64_t kMaxTransforms = kMaxClipTransforms;
    constexpr std::int64_t kMaxEmptyFrames = 100'000;
    const std::int64_t joints = std::max(1, m_skeleton.size());
    if (declared > kMaxTransforms / joints || (channels == 0 && declared > kMaxEmptyFrames))
        return makeError(Error::Kind::Parse,
            "frame count " + std::to_string(declared) + " x " + std::to_string(joints)
                + " joints is larger than this reader accepts",
            m_name, framesLine, framesCol);
    // Values go straight into the clip's channel matrix, sized from the declared count (as far as the
    // bytes can back it): one allocation and no copy.
    ChannelMatrix values(Eigen::Index(std::min<std::size_t>(std::size_t(declared), plausible)), channels);

    std::int64_t frames = 0;
    if (channels == 0) {
        frames = declared; // nothing to read per frame
        if (!peekToken().empty())
            return expected("end of file (the skeleton has no channels)");
    } else {
        for (;;) {
            skipSpace();
            if (m_p >= m_end)
                break;
            const int rowLine = m_line;
            if (Eigen::Index(frames) == values.rows()) { // more frames than Frames: said
                if (frames >= kMaxTransforms / joints)
                    return errorHere("the file has more than " + std::to_string(frames) + " frames x "
                        + std::to_string(joints) + " joints, more than this reader accepts");
                values.conservativeResize(std::max<Eigen::Index>(16, 2 * values.rows()), channels);
            }
            double* row = values.row(Eigen::Index(frames)).data();
            for (int c = 0; c < channels; ++c) {
                skipBlanks();
                if (m_p >= m_end || isNewline(*m_p))
                    return errorHere("frame " + std::to_string(frames + 1) + " (line " + std::to_string(rowLine)
                        + ") has " + std::to_string(c) + " values, expected " + std::to_string(channels));
                // Fast path for a plain number; anything else goes through number() for its message.
                double v;
                const auto [ptr, ec] = std::from_chars(m_p, m_end, v);
                if (ec == std::errc() && (ptr == m_end || isSpace(*ptr)) && std::abs(v) <= limits::kMaxClipValue)
                    m_p = ptr;
                else if (!number(v, error, "a channel value"))
                    return error;
                row[c] = v;
            }
            skipBlanks();
            if (m_p < m_end && !isNewline(*m_p))
                return errorHere("frame " + std::to_string(frames + 1) + " has more than " + std::to_string(channels)
                    + " values, expected " + std::to_string(channels) + "; found " + describe(peekToken()));
            ++frames;
        }
        if (frames < declared)
            return errorHere("file ends after " + std::to_string(frames) + " frames, expected "
                + std::to_string(declared) + " (Frames: on line " + std::to_string(framesLine) + ")");
        if (frames > declared)
            m_warnings.push_back("Frames: says " + std::to_string(declared) + " but the file has "
                + std::to_string(frames) + " frames; all were read");
    }
    if (frames > kMaxTransforms / joints)
        return makeError(Error::Kind::Parse,
            "the file has " + std::to_string(frames) + " frames x " + std::to_string(joints)
                + " joints, more than this reader accepts",
            m_name, framesLine, framesCol);
    if (frames == 0)
        m_warnings.push_back("the file has no frames (skeleton only)");

    clip.skeleton = std::move(m_skeleton);
    if (channels > 0) {
        if (values.rows() != Eigen::Index(frames))
            values.conservativeResize(Eigen::Index(frames), channels);
        clip.sourceChannels = std::move(values);
        // applyChannelRow writes every joint's transform (end sites too), so the transforms are not
        // initialised first.
        clip.frameCount = int(frames);
        clip.translations.resize(std::size_t(frames) * std::size_t(clip.skeleton.size()));
        clip.rotations.resize(clip.translations.size());
        for (int f = 0; f < clip.frameCount; ++f)
            applyChannelRow(clip, f, clip.sourceChannels.row(f).data());
    } else {
        clip.resetTransforms(int(frames));
    }
    return std::nullopt;
}

// What the bytes are when they are not BVH text, for the first error message; empty when they may be.
std::string_view notText(std::string_view text)
{
    const std::string_view head = text.substr(0, 512);
    if (head.substr(0, 2) == "\xFF\xFE" || head.substr(0, 2) == "\xFE\xFF"
        || (head.size() >= 4 && ((head[0] == 0) != (head[1] == 0)) && ((head[2] == 0) != (head[3] == 0))))
        return "UTF-16 text (save as UTF-8)";
    if (head.substr(0, 18) == "Kaydara FBX Binary" || head.substr(0, 5) == "; FBX"
        || head.find("FBXHeaderExtension") != std::string_view::npos)
        return "an FBX file, not BVH (name it .fbx)";
    for (const char c : head) {
        const auto u = static_cast<unsigned char>(c);
        if (u == 0 || (u < 32 && !isSpace(c)) || u == 127)
            return "binary data";
    }
    return {};
}

Result<Clip> Parser::run()
{
    if (!equalsIgnoreCase(peekToken(), "HIERARCHY")) {
        const std::string_view what = notText(std::string_view(m_p, std::size_t(m_end - m_p)));
        if (!what.empty())
            return errorHere(std::string(what.substr(0, 3) == "an " ? "expected 'HIERARCHY': this looks like "
                                                                    : "expected 'HIERARCHY', found ")
                + std::string(what));
    }
    if (!takeKeyword("HIERARCHY"))
        return expected("'HIERARCHY'");
    if (!equalsIgnoreCase(peekToken(), "ROOT"))
        return expected("'ROOT'");
    while (equalsIgnoreCase(peekToken(), "ROOT")) {
        m_p += 4;
        if (auto e = parseJoint(-1, false, 0))
            return *e;
    }
    if (!takeKeyword("MOTION"))
        return expected("'ROOT' or 'MOTION'");

    Clip clip;
    if (auto e = parseMotion(clip))
        return *e;
    if (clip.skeleton.roots().size() > 1)
        m_warnings.push_back("the file has " + std::to_string(clip.skeleton.roots().size()) + " ROOTs; all were read");
    clip.sourceFormat = "BVH";
    clip.sourcePath = m_name;
    clip.warnings = std::move(m_warnings);
    return clip;
}

} // namespace

Result<Clip> parseBvh(std::string_view text, const std::filesystem::path& sourceName, const BvhReadOptions& options)
{
    Parser parser(text, sourceName, options);
    return parser.run();
}

Result<Clip> readBvh(const std::filesystem::path& file, const BvhReadOptions& options)
{
    // The bytes go into a buffer this thread keeps from one file to the next. A new buffer per file was
    // handed fresh pages by the allocator every time (the parse's own allocations between its malloc and
    // free make glibc trim the heap), and faulting in a page per 4 KB of text cost 0.5 s over 1,935
    // Bandai-Namco files: more than reading them (0.08 s). A buffer over 64 MB is not kept.
    thread_local std::string buffer;
    constexpr std::size_t kKeptCapacity = std::size_t(64) << 20;
    const Status read = readFileInto(file, buffer);
    Result<Clip> clip = read ? parseBvh(buffer, file, options) : Result<Clip>(read.error());
    if (buffer.capacity() > kKeptCapacity)
        std::string().swap(buffer);
    return clip;
}

} // namespace ms::io
