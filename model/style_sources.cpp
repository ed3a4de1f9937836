#include "model/style_sources.h"

#include "model/dataset.h"
#include "model/model_rig.h"

#include "io/clip_file.h"

#include <algorithm>
#include <cctype>

namespace ms::model {

namespace {

// A readable, file-name-safe token.
std::string slug(std::string s)
{
    for (char& c : s)
        if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.'))
            c = '-';
    return s;
}

std::string lowerExtension(const std::filesystem::path& p)
{
    std::string ext = p.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return ext;
}

bool writable(const std::string& extension)
{
    const std::vector<std::string> all = io::writableExtensions();
    return std::find(all.begin(), all.end(), extension) != all.end();
}

} // namespace

NamedStyleSource labelSource(const std::string& label)
{
    return { StyleSource::fromLabel(label), "label-" + slug(label) };
}

NamedStyleSource priorSource()
{
    return { StyleSource::prior(), "prior" };
}

std::vector<std::filesystem::path> clipFilesOf(const std::filesystem::path& path)
{
    std::error_code ec;
    if (!std::filesystem::is_directory(path, ec))
        return { path };
    std::vector<std::filesystem::path> out;
    for (const auto& e : std::filesystem::directory_iterator(path, ec))
        if (e.is_regular_file() && writable(lowerExtension(e.path()))) // the formats that carry skeletal motion
            out.push_back(e.path());
    std::sort(out.begin(), out.end());
    return out;
}

Result<NamedStyleSource> referenceSource(
    const std::vector<std::filesystem::path>& references, const std::function<bool()>& cancelled)
{
    if (references.empty())
        return makeError(Error::Kind::Usage, "a reference style needs at least one clip");
    std::vector<io::Clip> clips;
    std::vector<std::string> labels;
    for (const std::filesystem::path& r : references) {
        const std::vector<std::filesystem::path> files = clipFilesOf(r);
        if (files.empty())
            return makeError(Error::Kind::Usage, "the folder holds no BVH, FBX or glTF clips", r);
        for (const auto& f : files) {
            if (cancelled && cancelled())
                return makeError(Error::Kind::Cancelled, "superseded");
            Result<io::Clip> c = io::readClip(f);
            if (!c)
                return c.error();
            Result<ModelInput> onModel = toModelSkeleton(*c);
            if (!onModel)
                return makeError(onModel.error().kind, onModel.error().message, f);
            clips.push_back(std::move(onModel->clip));
            Result<ClipEntry> e = describeClip(f);
            labels.push_back(e ? e->style : std::string());
        }
    }
    const std::filesystem::path& first = references.front();
    NamedStyleSource s;
    s.name = (clips.size() == 1 ? "ref-" : "refs-")
        + slug(first.filename().empty() ? first.parent_path().filename().string() : first.stem().string());
    s.source = StyleSource::fromReferences(std::move(clips), std::move(labels));
    return s;
}

std::string contentLabelFor(const std::filesystem::path& content, const Stylizer& stylizer)
{
    Result<ClipEntry> entry = describeClip(content);
    if (!entry || entry->style.empty())
        return {};
    if (!stylizer.supervised())
        return entry->style; // unused by the unsupervised model
    const std::vector<std::string>& labels = stylizer.labels();
    // A label of another data set: the model's default.
    return std::find(labels.begin(), labels.end(), entry->style) != labels.end() ? entry->style : std::string();
}

std::string resultStem(const std::filesystem::path& content, const std::string& sourceName, unsigned long long seed)
{
    return slug(content.stem().string()) + "_" + sourceName + "_s" + std::to_string(seed);
}

std::string resultExtension(const std::filesystem::path& content)
{
    const std::string ext = lowerExtension(content);
    return writable(ext) ? ext : ".bvh";
}

} // namespace ms::model
