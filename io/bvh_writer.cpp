#include "io/bvh.h"
#include "io/clip_values.h"
#include "io/file_io.h"

#include <charconv>
#include <cmath>
#include <optional>
#include <vector>

namespace ms::io {

namespace {

class Writer
{
public:
    explicit Writer(const BvhWriteOptions& options)
        : m_options(options)
    {
        m_out.reserve(1 << 16);
    }

    void number(double v)
    {
        if (v == 0.0)
            v = 0.0; // no "-0"
        char buffer[64];
        const auto result = m_options.decimals < 0
            ? std::to_chars(buffer, buffer + sizeof buffer, v)
            : std::to_chars(buffer, buffer + sizeof buffer, v, std::chars_format::fixed, m_options.decimals);
        m_out.append(buffer, result.ptr);
    }
    void text(std::string_view s) { m_out += s; }
    void indent(int depth) { m_out.append(std::size_t(depth), '\t'); }
    std::string take() { return std::move(m_out); }

private:
    const BvhWriteOptions& m_options;
    std::string m_out;
};

// Writes joint j and its subtree; appends the joints in file (depth-first) order to `order`.
// A name the reader gives back unchanged: one line, trimmed, not ending in the '{' that may follow
// a name on its line; empty names (from other formats) become "joint<N>".
std::string writableName(const std::string& name, int index)
{
    std::string out = name;
    for (char& c : out)
        if (c == '\n' || c == '\r' || c == '\t' || c == '\v' || c == '\f')
            c = ' ';
    while (!out.empty() && out.back() == ' ')
        out.pop_back();
    while (!out.empty() && out.front() == ' ')
        out.erase(out.begin());
    if (!out.empty() && out.back() == '{')
        out.back() = '_';
    return out.empty() ? "joint" + std::to_string(index) : out;
}

void writeJoint(Writer& w, const Skeleton& sk, const std::vector<std::vector<int>>& children, int j, int depth,
    std::vector<int>& order)
{
    order.push_back(j);
    const Joint& joint = sk.joints[j];
    w.indent(depth);
    if (joint.isEndSite) {
        w.text(joint.name.empty() ? "End Site\n" : "End Site " + writableName(joint.name, j) + "\n");
    } else {
        w.text(joint.parent < 0 ? "ROOT " : "JOINT ");
        w.text(writableName(joint.name, j));
        w.text("\n");
    }
    w.indent(depth);
    w.text("{\n");
    w.indent(depth + 1);
    w.text("OFFSET");
    for (int i = 0; i < 3; ++i) {
        w.text(" ");
        w.number(joint.offset[i]);
    }
    w.text("\n");
    if (!joint.isEndSite) {
        w.indent(depth + 1);
        w.text("CHANNELS ");
        w.text(std::to_string(joint.channels.size()));
        for (Channel c : joint.channels) {
            w.text(" ");
            w.text(toString(c));
        }
        w.text("\n");
    }
    for (int c : children[j])
        writeJoint(w, sk, children, c, depth + 1, order);
    w.indent(depth);
    w.text("}\n");
}

// Joint channels as formatBvh's threeOrSixChannels asks; unchanged when already 3 or 6 of them with
// three distinct rotation axes (and, for 6, the three position axes).
std::vector<Channel> threeOrSix(const Joint& joint)
{
    bool rotation[3] = { false, false, false }, position = false, repeated = false;
    std::vector<Channel> rotations;
    int positions = 0;
    for (Channel c : joint.channels) {
        if (isPosition(c)) {
            position = true;
            ++positions;
            continue;
        }
        bool& seen = rotation[int(axisOf(c))];
        repeated = repeated || seen;
        if (!seen)
            rotations.push_back(c);
        seen = true;
    }
    if (!repeated && rotations.size() == 3 && (positions == 0 || (positions == 3 && joint.channels.size() == 6)))
        return joint.channels;
    if (rotations.empty())
        rotations = { Channel::Zrotation, Channel::Xrotation, Channel::Yrotation };
    for (int a = 0; a < 3 && rotations.size() < 3; ++a)
        if (!rotation[a])
            rotations.push_back(Channel(int(Channel::Xrotation) + a));
    std::vector<Channel> out;
    if (position)
        out = { Channel::Xposition, Channel::Yposition, Channel::Zposition };
    out.insert(out.end(), rotations.begin(), rotations.end());
    return out;
}

} // namespace

std::string formatBvh(const Clip& original, const BvhWriteOptions& options)
{
    const bool exact = original.sourceChannels.rows() == original.frameCount
        && original.sourceChannels.cols() == original.skeleton.channelCount();
    std::optional<Clip> relaid;
    if (!exact && options.threeOrSixChannels) {
        Skeleton layout = original.skeleton;
        bool changed = false;
        for (Joint& joint : layout.joints) {
            if (joint.isEndSite)
                continue;
            std::vector<Channel> channels = threeOrSix(joint);
            changed = changed || channels != joint.channels;
            joint.channels = std::move(channels);
        }
        if (changed) {
            // Same transforms, new layout: the channels below are derived in it.
            relaid = original;
            relaid->skeleton = std::move(layout);
            relaid->sourceChannels.resize(0, 0);
        }
    }
    const Clip& clip = relaid ? *relaid : original;
    const Skeleton& sk = clip.skeleton;
    std::vector<std::vector<int>> children(sk.joints.size());
    for (int j = 0; j < sk.size(); ++j)
        if (sk.joints[j].parent >= 0)
            children[sk.joints[j].parent].push_back(j);

    Writer w(options);
    w.text("HIERARCHY\n");
    std::vector<int> order; // the file's joint order; the skeleton's may differ (e.g. breadth-first)
    for (int root : sk.roots())
        writeJoint(w, sk, children, root, 0, order);
    w.text("MOTION\nFrames: ");
    w.text(std::to_string(clip.frameCount));
    w.text("\nFrame Time: ");
    w.number(clip.frameTime);
    w.text("\n");

    const ChannelMatrix channels = channelMatrix(clip);
    const std::vector<int> offsets = sk.channelOffsets();
    for (Eigen::Index f = 0; f < channels.rows(); ++f) {
        bool first = true;
        for (int j : order) {
            for (std::size_t k = 0; k < sk.joints[j].channels.size(); ++k) {
                if (!first)
                    w.text(" ");
                first = false;
                w.number(channels(f, offsets[j] + Eigen::Index(k)));
            }
        }
        w.text("\n");
    }
    return w.take();
}

Status writeBvh(const Clip& clip, const std::filesystem::path& file, const BvhWriteOptions& options, WriteMode mode)
{
    if (const std::string problem = clip.skeleton.validate(); !problem.empty())
        return makeError(Error::Kind::Unsupported, "cannot write BVH: " + problem, file);
    // No "nan" or "inf" ever reaches a file, nor a value our reader would refuse.
    if (const std::string problem = clipValueProblem(clip); !problem.empty())
        return makeError(Error::Kind::Model, "cannot write BVH: " + problem, file);
    return writeFileAtomically(file, formatBvh(clip, options), mode);
}

} // namespace ms::io
