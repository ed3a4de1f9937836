#pragma once
// The studio's body-part mix (workspace_state.h's BodyMix) as one more result: the upper body of one
// result over the lower body of another (or of the content), named like the samples so that it is
// shown and exported as they are. Cheap (no model): remade whenever the results or the choice change.
// Qt Core only.

#include "io/joint_map.h"
#include "widgets/session/stylize_job.h"
#include "widgets/session/workspace_state.h"

#include <memory>
#include <vector>

namespace ms::session {

// "content", "sample 2", "favourite 1" (1-based, as the studio shows them).
QString resultRefName(const ResultRef& ref);

class ResultMixer
{
public:
    // The mix `mix` picks from the content, the current samples and the favourites' results, on the
    // content's skeleton: style "mix: upper sample 2 · lower content", display name "CONTENT · " and
    // the style, file stem CONTENT_mix_upper-STYLE-sSEED_lower-content, the samples' extension (the
    // content's format). An error names a side that is not there or why the clips cannot be mixed.
    // The content's joint map is detected once per content.
    Result<StylizeResult> mix(const QString& contentPath, const std::shared_ptr<const io::Clip>& content,
        const std::vector<StylizeResult>& samples, const BodyMix& mix,
        const std::vector<StylizeResult>& favourites = {});

private:
    std::shared_ptr<const io::Clip> m_mapped; // the content whose skeleton m_map is of
    Result<io::JointMap> m_map = io::JointMap();
};

} // namespace ms::session
