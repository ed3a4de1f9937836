#pragma once
// Restyling one content clip with one style source at many strengths and interpolation weights, as
// while a slider is dragged. prepare() does once what does not depend on the two weights: the
// content's features, latents and content codes, the style codes of both sources and of the
// content's own style, and the samples' noise. update() then runs only the style mix, the generator,
// the decoder, the global motion regressor and the clean-up. Its results equal Stylizer::stylize's
// with the same options and weights. Torch-free.

#include "model/stylizer.h"

#include <memory>
#include <vector>

namespace ms::model {

struct StylizePlan;

class LiveStylizer
{
public:
    // `stylizer` must outlive the result. options.strength and options.towardsWeight are not used
    // here (update() takes them); with options.towards the second source is encoded too.
    static Result<LiveStylizer> prepare(
        const Stylizer& stylizer, const io::Clip& content, const StyleSource& style, const StylizeOptions& options);

    LiveStylizer(LiveStylizer&&) noexcept;
    LiveStylizer& operator=(LiveStylizer&&) noexcept;
    ~LiveStylizer();

    bool interpolates() const; // prepared with a second source
    int samples() const;

    // The samples at `strength` and, when interpolating, `towardsWeight` (else ignored): what
    // Stylizer::stylize returns for the prepared options with these two values.
    Result<std::vector<StylizedClip>> update(
        double strength, double towardsWeight, StylizeTimings* timings = nullptr) const;

private:
    LiveStylizer(const Stylizer* stylizer, std::unique_ptr<StylizePlan> plan);
    const Stylizer* m_stylizer = nullptr;
    std::unique_ptr<StylizePlan> m_plan;
};

} // namespace ms::model
