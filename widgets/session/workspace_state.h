#pragma once
// What the user has set up for stylizing, as plain values: the content, the style source and its
// parameters, the samples' seeds, the favourites kept across restyles and the body-part mix. The
// studio's style dock and grid are views of it; undo/redo, the project file and the autosave store
// and restore it whole. Qt Core only.

#include <QString>
#include <QStringList>

#include <cmath>
#include <tuple>
#include <vector>

namespace ms::session {

// Samples of one style in the studio: with the content, a mix and a favourite they fill the largest
// grid (render::kMaxCells).
inline constexpr int kMaxSamples = 9;

// One style source with its parameters: what `motionstyle stylize` takes for one run.
struct StyleSettings {
    enum class Source { Reference, Label, Prior };
    Source source = Source::Label;
    QStringList references; // clip files or folders (Reference)
    QString label; // Label: one of the supervised model's labels
    int samples = 4; // 1 to kMaxSamples
    unsigned long long seed = 1; // sample i uses seed + i unless re-rolled (WorkspaceState::seeds)
    double strength = 1.0; // 0: the content's own style, 1: the target's
    bool cleanup = true;
    // Interpolation between the source and a second one of the same kind: a second reference set,
    // a second label, or (Prior) a second prior draw with its own seed. towardsWeight 0: only the
    // first.
    bool interpolate = false;
    QStringList towardsReferences;
    QString towardsLabel;
    unsigned long long towardsSeed = 2;
    double towardsWeight = 0.5;

    auto tied() const
    {
        return std::tie(source, references, label, samples, seed, strength, cleanup, interpolate, towardsReferences,
            towardsLabel, towardsSeed, towardsWeight);
    }
    bool operator==(const StyleSettings& o) const { return tied() == o.tied(); }
    bool operator!=(const StyleSettings& o) const { return !(*this == o); }
};

// The two weights as the dock's sliders step them (hundredths): equal steps are the same weight.
inline bool sameWeight(double a, double b)
{
    return std::lround(a * 100) == std::lround(b * 100);
}

// The keys ("style.seed", ...) of the settings that differ from `a` to `b`: an undo step merges
// consecutive changes of one key (a drag, typed digits).
inline QStringList changedSettings(const StyleSettings& a, const StyleSettings& b)
{
    QStringList keys;
    auto note = [&keys](bool differs, const char* key) {
        if (differs)
            keys << QString::fromLatin1(key);
    };
    note(a.source != b.source, "style.source");
    note(a.references != b.references, "style.references");
    note(a.label != b.label, "style.label");
    note(a.samples != b.samples, "style.samples");
    note(a.seed != b.seed, "style.seed");
    note(!sameWeight(a.strength, b.strength), "style.strength");
    note(a.cleanup != b.cleanup, "style.cleanup");
    note(a.interpolate != b.interpolate, "style.interpolate");
    note(a.towardsReferences != b.towardsReferences, "style.towardsReferences");
    note(a.towardsLabel != b.towardsLabel, "style.towardsLabel");
    note(a.towardsSeed != b.towardsSeed, "style.towardsSeed");
    note(!sameWeight(a.towardsWeight, b.towardsWeight), "style.towardsWeight");
    return keys;
}

// Where one half of a body-part mix comes from: the content, a current sample, or a favourite.
struct ResultRef {
    enum class Kind { Content, Sample, Favourite };
    Kind kind = Kind::Content;
    int index = 0; // sample or favourite index

    bool operator==(const ResultRef& o) const { return kind == o.kind && index == o.index; }
    bool operator!=(const ResultRef& o) const { return !(*this == o); }
};

// A result kept while the style changes: the settings and the seed that made it.
struct Favourite {
    StyleSettings style;
    unsigned long long seed = 1;
    bool sampleAll = false; // reference styles: drawn from the spread, not the mean (re-rolled)

    bool operator==(const Favourite& o) const { return style == o.style && seed == o.seed && sampleAll == o.sampleAll; }
    bool operator!=(const Favourite& o) const { return !(*this == o); }
};

// Upper body from one result, lower body (and the root) from another, blended along the spine.
struct BodyMix {
    bool enabled = false;
    ResultRef upper { ResultRef::Kind::Sample, 0 };
    ResultRef lower { ResultRef::Kind::Content, 0 };

    bool operator==(const BodyMix& o) const { return enabled == o.enabled && upper == o.upper && lower == o.lower; }
    bool operator!=(const BodyMix& o) const { return !(*this == o); }
};

struct WorkspaceState {
    QString content; // the content clip's file ("" without content)
    StyleSettings style;
    // The current samples' seeds, style.samples of them: style.seed + i unless re-rolled. A
    // re-rolled sample of a reference style draws from the spread (sampleAll).
    std::vector<unsigned long long> seeds;
    std::vector<bool> sampleAll;
    std::vector<Favourite> favourites;
    BodyMix mix;

    bool operator==(const WorkspaceState& o) const
    {
        return content == o.content && style == o.style && seeds == o.seeds && sampleAll == o.sampleAll
            && favourites == o.favourites && mix == o.mix;
    }
    bool operator!=(const WorkspaceState& o) const { return !(*this == o); }
};

} // namespace ms::session
