// Binary FBX 7.4 writer (io/fbx_writer.h). The record layout follows the format as Blender's own
// reader and writer (io_scene_fbx: parse_fbx.py, encode_bin.py) and Assimp's FBX reader handle it:
//
//   file   = 27-byte header ("Kaydara FBX Binary  \0\x1a\0", uint32 version), records, a null record
//            (13 zero bytes), the footer
//   record = uint32 end offset (absolute), uint32 property count, uint32 property bytes, uint8 name
//            length, name, properties, then (when it has children, or no properties) the child records
//            and a null record
//   property = one type byte and its value: I int32, L int64, D double, S/R uint32 length and bytes;
//            arrays (i, l, f) uint32 count, uint32 encoding (0: raw), uint32 bytes, the values
//
// Every object is a top-level Objects record "Type" (int64 id, "name\0\1Class", "subclass") and is
// tied to others by Connections records: "OO" (child, parent) and "OP" (source, target, property).

#include "io/fbx_writer.h"

#include "io/assimp_scene.h"
#include "io/export_common.h"
#include "io/file_io.h"
#include "io/rotation.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <deque>
#include <limits>
#include <optional>
#include <string_view>
#include <vector>

namespace ms::io {

namespace {

constexpr std::int64_t kTicksPerSecond = 46186158000; // FBX's KTime unit
constexpr std::uint32_t kVersion = 7400;

class Record
{
public:
    explicit Record(std::string name)
        : m_name(std::move(name))
    { }

    Record& add(std::string name)
    {
        m_children.emplace_back(std::move(name));
        return m_children.back();
    }
    // A record that holds a nested list even when it has none (Assimp requires a scope for some).
    Record& scope()
    {
        m_scope = true;
        return *this;
    }

    Record& i32(std::int32_t v) { return scalar('I', v); }
    Record& i64(std::int64_t v) { return scalar('L', v); }
    Record& f64(double v) { return scalar('D', v); }
    Record& str(std::string_view s) { return bytes('S', s); }
    Record& raw(std::string_view s) { return bytes('R', s); }
    Record& i32s(const std::vector<std::int32_t>& v) { return array('i', v); }
    Record& i64s(const std::vector<std::int64_t>& v) { return array('l', v); }
    Record& f32s(const std::vector<float>& v) { return array('f', v); }

    void write(std::string& out) const
    {
        const std::size_t start = out.size();
        out.append(12, '\0');
        out.push_back(char(m_name.size()));
        out += m_name;
        out += m_props;
        if (!m_children.empty() || m_props.empty() || m_scope) {
            for (const Record& c : m_children)
                c.write(out);
            out.append(13, '\0');
        }
        put32(out, start, std::uint32_t(out.size()));
        put32(out, start + 4, m_count);
        put32(out, start + 8, std::uint32_t(m_props.size()));
    }

    void writeChildren(std::string& out) const
    {
        for (const Record& c : m_children)
            c.write(out);
        out.append(13, '\0');
    }

    static void put32(std::string& out, std::size_t at, std::uint32_t v)
    {
        for (int i = 0; i < 4; ++i)
            out[at + std::size_t(i)] = char((v >> (8 * i)) & 0xff);
    }

private:
    template <class T> void append(const T& v)
    {
        char b[sizeof(T)];
        std::memcpy(b, &v, sizeof(T)); // little-endian host (x86-64, arm64)
        m_props.append(b, sizeof(T));
    }
    template <class T> Record& scalar(char type, T v)
    {
        m_props.push_back(type);
        append(v);
        ++m_count;
        return *this;
    }
    Record& bytes(char type, std::string_view s)
    {
        m_props.push_back(type);
        append(std::uint32_t(s.size()));
        m_props.append(s);
        ++m_count;
        return *this;
    }
    template <class T> Record& array(char type, const std::vector<T>& v)
    {
        m_props.push_back(type);
        append(std::uint32_t(v.size()));
        append(std::uint32_t(0));
        append(std::uint32_t(v.size() * sizeof(T)));
        if (!v.empty())
            m_props.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
        ++m_count;
        return *this;
    }

    std::string m_name;
    std::string m_props;
    std::uint32_t m_count = 0;
    bool m_scope = false;
    std::deque<Record> m_children; // a deque: references to earlier children stay valid
};

// A Properties70 entry: P: name, type, label, flags, values...
Record& property(
    Record& props, std::string_view name, std::string_view type, std::string_view label, std::string_view flags = "")
{
    return props.add("P").str(name).str(type).str(label).str(flags);
}

void vector3(Record& props, std::string_view name, const Eigen::Vector3d& v, bool animated)
{
    property(props, name, name, "", animated ? "A+" : "A").f64(v.x()).f64(v.y()).f64(v.z());
}

std::string nameClass(std::string name, std::string_view cls)
{
    for (char& c : name)
        if (c == '\0')
            c = '_';
    name.push_back('\0');
    name.push_back('\1');
    return name.append(cls);
}

// FBX time modes (FbxTime::EMode) with a fixed rate; any other rate is custom (14) with CustomFrameRate.
// A rate within 1e-5 of one of them is taken as it: BVH writes its Frame Time with six digits.
double standardRate(double fps, int& mode)
{
    struct Mode {
        double fps;
        int code;
    };
    constexpr Mode kModes[]
        = { { 120, 1 }, { 100, 2 }, { 60, 3 }, { 50, 4 }, { 48, 5 }, { 30, 6 }, { 25, 10 }, { 24, 11 }, { 1000, 12 } };
    for (const Mode& m : kModes)
        if (std::abs(fps - m.fps) <= 1e-5 * m.fps) {
            mode = m.code;
            return m.fps;
        }
    mode = 14;
    return fps;
}

// FBX's RotationOrder for ours: FBX names the axes in the order they apply (eEulerXYZ: X first, so
// R = Rz * Ry * Rx), ours from the outermost (Zyx: R = Rz * Ry * Rx).
int fbxRotationOrder(RotationOrder order)
{
    switch (order) {
    case RotationOrder::Zyx: return 0; // XYZ
    case RotationOrder::Yzx: return 1; // XZY
    case RotationOrder::Xzy: return 2; // YZX
    case RotationOrder::Zxy: return 3; // YXZ
    case RotationOrder::Yxz: return 4; // ZXY
    case RotationOrder::Xyz: return 5; // ZYX
    }
    return 0;
}

} // namespace

std::string formatFbx(const Clip& clip)
{
    const Skeleton& sk = clip.skeleton;
    const int J = sk.size();
    const int F = clip.frameCount;
    std::string rootName;
    const std::vector<std::string> names = detail::exportNodeNames(sk, rootName);
    const std::string takeName = clip.sourcePath.empty() ? "motion" : clip.sourcePath.stem().string();

    int timeMode = 14;
    const double fps = standardRate(clip.fps(), timeMode);
    std::vector<std::int64_t> keyTimes(static_cast<std::size_t>(F));
    for (int f = 0; f < F; ++f)
        keyTimes[f] = std::llround(double(f) / fps * double(kTicksPerSecond));
    const std::int64_t stop = keyTimes.empty() ? 0 : keyTimes.back();
    const ClipUnit unit = detail::exportUnit(clip);
    const double centimetresPerUnit = unit.declared || unit.unit != LengthUnit::Unknown ? unit.metresPerUnit * 100 : 1;

    // Euler angles (degrees) per animated joint, components x, y, z: the joint's own channel values when it
    // has three rotation channels (exact for a clip read from BVH), else derived in FBX's default XYZ.
    const ChannelMatrix channels = channelMatrix(clip);
    const std::vector<int> columns = sk.channelOffsets();

    std::int64_t nextId = 1000000;
    const auto newId = [&] { return nextId++; };
    std::vector<std::int64_t> modelIds(static_cast<std::size_t>(J)), attributeIds(static_cast<std::size_t>(J));
    for (int j = 0; j < J; ++j) {
        modelIds[j] = newId();
        attributeIds[j] = newId();
    }
    const std::int64_t stackId = newId(), layerId = newId();

    Record root("");
    {
        Record& header = root.add("FBXHeaderExtension");
        header.add("FBXHeaderVersion").i32(1003);
        header.add("FBXVersion").i32(std::int32_t(kVersion));
        header.add("EncryptionType").i32(0);
        Record& stamp = header.add("CreationTimeStamp");
        for (const auto& [field, value] : { std::pair<const char*, int> { "Version", 1000 }, { "Year", 1970 },
                 { "Month", 1 }, { "Day", 1 }, { "Hour", 10 }, { "Minute", 0 }, { "Second", 0 }, { "Millisecond", 0 } })
            stamp.add(field).i32(value);
        header.add("Creator").str("MotionStyle");
    }
    // The fixed FileId and CreationTime pair Blender's writer puts in every file (the two go together).
    root.add("FileId").raw(std::string_view("\x28\xb3\x2a\xeb\xb6\x24\xcc\xc2\xbf\xc8\xb0\x2a\xa9\x2b\xfc\xf1", 16));
    root.add("CreationTime").str("1970-01-01 10:00:00:000");
    root.add("Creator").str("MotionStyle");
    {
        Record& settings = root.add("GlobalSettings");
        settings.add("Version").i32(1000);
        Record& p = settings.add("Properties70");
        // Y up, Z front, X right: the axes of the clip (BVH and glTF are Y up).
        property(p, "UpAxis", "int", "Integer").i32(1);
        property(p, "UpAxisSign", "int", "Integer").i32(1);
        property(p, "FrontAxis", "int", "Integer").i32(2);
        property(p, "FrontAxisSign", "int", "Integer").i32(1);
        property(p, "CoordAxis", "int", "Integer").i32(0);
        property(p, "CoordAxisSign", "int", "Integer").i32(1);
        property(p, "OriginalUpAxis", "int", "Integer").i32(1);
        property(p, "OriginalUpAxisSign", "int", "Integer").i32(1);
        property(p, "UnitScaleFactor", "double", "Number").f64(centimetresPerUnit);
        property(p, "OriginalUnitScaleFactor", "double", "Number").f64(centimetresPerUnit);
        property(p, "TimeMode", "enum", "").i32(timeMode);
        property(p, "TimeSpanStart", "KTime", "Time").i64(0);
        property(p, "TimeSpanStop", "KTime", "Time").i64(stop);
        // Blender takes CustomFrameRate for any mode it has no rate for (1000 fps among them).
        property(p, "CustomFrameRate", "double", "Number").f64(fps);
    }
    {
        Record& documents = root.add("Documents");
        documents.add("Count").i32(1);
        Record& document = documents.add("Document").i64(newId()).str("Scene").str("Scene");
        property(document.add("Properties70"), "ActiveAnimStackName", "KString", "").str(takeName);
        document.add("RootNode").i64(0);
    }
    root.add("References");

    Record& definitions = root.add("Definitions");
    Record& objects = root.add("Objects");
    Record& connections = root.add("Connections");
    const auto oo
        = [&](std::int64_t child, std::int64_t parent) { connections.add("C").str("OO").i64(child).i64(parent); };
    const auto op = [&](std::int64_t source, std::int64_t target, std::string_view prop) {
        connections.add("C").str("OP").i64(source).i64(target).str(prop);
    };

    int curveNodes = 0, curves = 0;
    const auto addCurveNode = [&](int j, const char* kind, const char* prop,
                                  const std::vector<std::vector<float>>& values, const Eigen::Vector3d& defaults) {
        const std::int64_t id = newId();
        Record& node = objects.add("AnimationCurveNode").i64(id).str(nameClass(kind, "AnimCurveNode")).str("");
        Record& p = node.add("Properties70");
        const char* axes[] = { "d|X", "d|Y", "d|Z" };
        for (int a = 0; a < 3; ++a)
            property(p, axes[a], "Number", "", "A").f64(defaults[a]);
        oo(id, layerId);
        op(id, modelIds[j], prop);
        ++curveNodes;
        for (int a = 0; a < 3; ++a) {
            const std::int64_t curveId = newId();
            Record& curve = objects.add("AnimationCurve").i64(curveId).str(nameClass("", "AnimCurve")).str("");
            curve.add("Default").f64(defaults[a]);
            curve.add("KeyVer").i32(4008);
            curve.add("KeyTime").i64s(keyTimes);
            curve.add("KeyValueFloat").f32s(values[a]);
            // One attribute shared by every key: linear interpolation (as Blender writes it).
            curve.add("KeyAttrFlags").i32s({ 1 << 2 | 1 << 8 | 1 << 13 | 1 << 14 });
            curve.add("KeyAttrDataFloat").f32s({ 0.0f, 0.0f, 9.419963346924634e-30f, 0.0f });
            curve.add("KeyAttrRefCount").i32s({ F });
            op(curveId, id, axes[a]);
            ++curves;
        }
    };

    for (int j = 0; j < J; ++j) {
        const Joint& joint = sk.joints[j];
        const std::optional<RotationOrder> own = joint.isEndSite ? std::nullopt : sk.rotationOrder(j);
        const RotationOrder order = own ? *own : RotationOrder::Zyx;

        Record& model = objects.add("Model").i64(modelIds[j]).str(nameClass(names[j], "Model")).str("LimbNode");
        model.add("Version").i32(232);
        Record& p = model.add("Properties70");
        property(p, "RotationActive", "bool", "").i32(1);
        property(p, "RotationOrder", "enum", "").i32(fbxRotationOrder(order));
        property(p, "InheritType", "enum", "").i32(1);
        property(p, "DefaultAttributeIndex", "int", "Integer").i32(0);
        const bool moves = std::any_of(joint.channels.begin(), joint.channels.end(), isPosition);
        vector3(p, "Lcl Translation", joint.offset, moves);
        vector3(p, "Lcl Rotation", Eigen::Vector3d::Zero(), !joint.isEndSite);
        vector3(p, "Lcl Scaling", Eigen::Vector3d::Ones(), false);
        if (!joint.isEndSite)
            property(p, detail::kChannelOrderKey, "KString", "", "U").str(detail::channelList(joint));
        model.add("Culling").str("CullingOff");
        oo(modelIds[j], joint.parent >= 0 ? modelIds[joint.parent] : 0);

        Record& attribute = objects.add("NodeAttribute")
                                .i64(attributeIds[j])
                                .str(nameClass(names[j], "NodeAttribute"))
                                .str("LimbNode");
        attribute.add("TypeFlags").str("Skeleton");
        oo(attributeIds[j], modelIds[j]);

        if (joint.isEndSite)
            continue;
        if (moves) {
            std::vector<std::vector<float>> t(3, std::vector<float>(static_cast<std::size_t>(F)));
            for (int f = 0; f < F; ++f)
                for (int a = 0; a < 3; ++a)
                    t[a][f] = float(clip.translation(f, j)[a]);
            addCurveNode(j, "T", "Lcl Translation", t, joint.offset);
        }
        std::vector<std::vector<float>> r(3, std::vector<float>(static_cast<std::size_t>(F)));
        if (own) {
            const std::array<Axis, 3> axes = axesOf(order);
            int k = 0;
            for (std::size_t c = 0; c < joint.channels.size(); ++c) {
                if (isPosition(joint.channels[c]))
                    continue;
                for (int f = 0; f < F; ++f)
                    r[int(axes[k])][f] = float(channels(f, columns[j] + Eigen::Index(c)));
                ++k;
            }
        } else {
            Eigen::Vector3d previous(0, 0, 0);
            for (int f = 0; f < F; ++f) {
                const Eigen::Vector3d angles = f == 0 ? quaternionToEuler(clip.rotation(f, j), order)
                                                      : quaternionToEulerNear(clip.rotation(f, j), order, previous);
                previous = angles;
                const std::array<Axis, 3> axes = axesOf(order);
                for (int k = 0; k < 3; ++k)
                    r[int(axes[k])][f] = float(radToDeg(angles[k]));
            }
        }
        addCurveNode(j, "R", "Lcl Rotation", r, Eigen::Vector3d::Zero());
    }

    Record& stack = objects.add("AnimationStack").i64(stackId).str(nameClass(takeName, "AnimStack")).str("");
    {
        Record& p = stack.add("Properties70");
        property(p, "LocalStart", "KTime", "Time").i64(0);
        property(p, "LocalStop", "KTime", "Time").i64(stop);
        property(p, "ReferenceStart", "KTime", "Time").i64(0);
        property(p, "ReferenceStop", "KTime", "Time").i64(stop);
    }
    objects.add("AnimationLayer").i64(layerId).str(nameClass("BaseLayer", "AnimLayer")).str("").scope();
    oo(layerId, stackId);

    definitions.add("Version").i32(100);
    definitions.add("Count").i32(1 + 2 * J + 2 + curveNodes + curves);
    for (const auto& [type, count] : { std::pair<const char*, int> { "GlobalSettings", 1 }, { "Model", J },
             { "NodeAttribute", J }, { "AnimationStack", 1 }, { "AnimationLayer", 1 },
             { "AnimationCurveNode", curveNodes }, { "AnimationCurve", curves } })
        definitions.add("ObjectType").str(type).add("Count").i32(count);

    Record& takes = root.add("Takes");
    takes.add("Current").str(takeName);
    Record& take = takes.add("Take").str(takeName);
    take.add("FileName").str(takeName + ".tak");
    take.add("LocalTime").i64(0).i64(stop);
    take.add("ReferenceTime").i64(0).i64(stop);

    std::string out("Kaydara FBX Binary  \0\x1a\0", 23);
    out.append(4, '\0');
    Record::put32(out, 23, kVersion);
    root.writeChildren(out); // the top-level records, then a null record
    // Footer: an id, padding to 16 bytes, the version, 120 zero bytes and a fixed 16-byte tail.
    out.append("\xfa\xbc\xab\x09\xd0\xc8\xd4\x66\xb1\x76\xfb\x83\x1c\xf7\x26\x7e", 16);
    out.append(4, '\0');
    const std::size_t pad = ((out.size() + 15) & ~std::size_t(15)) - out.size();
    out.append(pad == 0 ? 16 : pad, '\0');
    out.append(4, '\0');
    Record::put32(out, out.size() - 4, kVersion);
    out.append(120, '\0');
    out.append("\xf8\x5a\x8c\x6a\xde\xf5\xd9\x7e\xec\xe9\x0c\xe3\x75\x8f\x29\x0b", 16);
    return out;
}

Status writeFbx(const Clip& clip, const std::filesystem::path& file, WriteMode mode)
{
    if (std::string problem = detail::exportProblem(clip); !problem.empty())
        return makeError(Error::Kind::Model, "cannot export: " + problem, file);
    // Four float curves and their int64 key times per channel: refuse what 32-bit offsets cannot hold.
    const double estimate = double(clip.frameCount) * double(clip.skeleton.channelCount() + 6) * 16.0;
    if (estimate > double(std::numeric_limits<std::uint32_t>::max()))
        return makeError(
            Error::Kind::Unsupported, "cannot export: the clip is too long for one FBX file (over 4 GiB)", file);
    return writeFileAtomically(file, formatFbx(clip), mode);
}

} // namespace ms::io
