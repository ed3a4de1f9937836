#pragma once
// The style map of a library of clips, one implementation for `motionstyle map` and the studio's
// Style Map dock: the clip files of folders; each clip read, brought onto the model skeleton and
// encoded by a stylizer's style encoder (its mean, as a style reference is encoded), with the
// Bandai-Namco style label beside it; the codes embedded in 2D by t-SNE (model/tsne.h); the CSV files
// of the map and of the codes. Long steps report progress and stop when asked. Torch-free.

#include "model/stylizer.h"
#include "model/tsne.h"

#include "io/clip.h"
#include "io/error.h"

#include <Eigen/Core>

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace ms::model {

// One clip on the map.
struct StyleMapClip {
    std::filesystem::path file;
    std::string name; // the file's stem
    std::string label; // the Bandai-Namco style label beside the clip; empty without one
    std::string noLabel; // why `label` is empty, when it is known (model/dataset.h: ClipEntry::noStyleLabel)
    std::string action; // its Bandai-Namco content (action) label; empty without one (not in the CSV files)
    std::vector<float> code; // the style code (StylizerSizes::style values)
};

// What a long step has done: `done` of `total` clips encoded, then t-SNE iterations. Returning false
// stops the step, which then fails with a Cancelled error.
enum class StyleMapStage { Codes, Embedding };
using StyleMapProgress = std::function<bool(StyleMapStage stage, int done, int total)>;

// Every clip file (BVH, FBX, glTF, GLB) under the inputs, folders searched recursively (files are
// taken as given), sorted, without duplicates. Error: an input that is neither file nor folder.
Result<std::vector<std::filesystem::path>> styleMapFiles(const std::vector<std::filesystem::path>& inputs);

// The style code of a clip on any mappable skeleton (retargeted onto the model's first). A supervised
// stylizer also needs the clip's style label.
Result<std::vector<float>> styleCodeOf(const Stylizer& stylizer, const io::Clip& clip, const std::string& label = {});

struct StyleCodes {
    std::vector<StyleMapClip> clips; // in the files' order, without the skipped ones
    std::vector<std::string> skipped; // "file: reason" of each clip that could not be read, mapped or encoded
    double seconds = 0;
};

// The codes of `files`, one clip at a time: a bad clip is skipped, never the end of the run. Progress
// is reported every `progressEvery` clips and after the last. A supervised stylizer encodes each clip
// with its Bandai-Namco style label; a clip without a label it knows is skipped.
Result<StyleCodes> styleCodes(const Stylizer& stylizer, const std::vector<std::filesystem::path>& files,
    const StyleMapProgress& progress = {}, int progressEvery = 25);

// The default perplexity for n clips: `perplexity` lowered to (n - 1) / 3 (at least 1), as a
// perplexity needs about 3P neighbours.
double fittedPerplexity(int n, double perplexity = 30);

// The clips' codes as rows.
Eigen::MatrixXf codeMatrix(const std::vector<StyleMapClip>& clips);

// t-SNE of the clips' codes with `options` (its progress is replaced by `progress`'s Embedding stage).
Result<TsneResult> embedStyleCodes(
    const std::vector<StyleMapClip>& clips, TsneOptions options, const StyleMapProgress& progress = {});

// The clips without a style label, "name (why)" each, in the clips' order.
std::vector<std::string> unlabelledClips(const std::vector<StyleMapClip>& clips);
// "3 clips without a style label: a (why), b (why), c (why)", the first `listed` named, then
// "and N more"; empty when every clip has one.
std::string unlabelledSummary(const std::vector<StyleMapClip>& clips, int listed = 3);

// The map as CSV: "file,name,label,x,y", a row a clip (points: N x 2, in the clips' order).
std::string styleMapCsv(const std::vector<StyleMapClip>& clips, const Eigen::MatrixX2d& points);
// The codes as CSV: "file,name,label,c0,c1,...", 9 significant digits (exact for float).
std::string styleCodesCsv(const std::vector<StyleMapClip>& clips);
// Such a codes file back. Errors name the file and line.
Result<std::vector<StyleMapClip>> readStyleCodes(const std::filesystem::path& file);

// How much of the action the style codes carry. For every clip with a style and an action label,
// its `k` nearest neighbours among the other clips of its style (Euclidean distance between rows of
// `points`: map positions or the codes themselves); `share` is the fraction of those that also have
// its action, averaged over the clips. `chance` is the same fraction over all the other clips of its
// style (what neighbours drawn at random within the style would give), averaged likewise. Style
// codes free of the action bring share down to chance. A clip whose style has no other clip is left
// out; nullopt when no clip is left.
struct ActionEntanglement {
    double share = 0;
    double chance = 0;
    int clips = 0; // clips counted
    int k = 0;
};
std::optional<ActionEntanglement> actionEntanglement(
    const std::vector<StyleMapClip>& clips, const Eigen::MatrixXd& points, int k = 10);

// The clips' action labels from the Bandai-Namco JSON files beside them, where there are such files
// (a codes file does not carry them).
void readActionLabels(std::vector<StyleMapClip>& clips);

// RFC 4180 quoting where a field needs it.
std::string csvField(const std::string& s);
// Writes `text` to a temporary file beside `file`, then renames it over `file`.
Status writeTextFile(const std::filesystem::path& file, const std::string& text);

} // namespace ms::model
