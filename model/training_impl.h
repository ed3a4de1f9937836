#pragma once
// Internal: pieces shared by the training code (autoencoder, regressor, stylizer, classifier). Torch inside:
// included only by model/*.cpp.

#include "model/dataset.h"
#include "model/networks_impl.h"

#include <string>
#include <utility>
#include <vector>

namespace ms::model::detail {

// A clip's feature rows normalised with a model's statistics, ready to be cropped into batches.
struct NormClip {
    int rows = 0;
    std::vector<float> data; // rows x 260, normalised
};
std::vector<NormClip> normalise(const std::vector<FeatureClip>& clips, const Normalisation& norm);

// (B, 260, T) from crops (clip index, first row).
torch::Tensor makeBatch(const std::vector<NormClip>& clips, const std::vector<std::pair<int, int>>& crops, int T);

// SmoothL1 (Huber, beta 1) with mean reduction: the "L1" of every loss in this project.
torch::Tensor sl1(const torch::Tensor& a, const torch::Tensor& b);

std::string joinInts(const std::vector<int>& v);

// Copies the values of `src` into `dst` (named parameters of two instances of the same networks, in
// the same order): a checkpoint's weights into the networks being trained.
void copyParameters(const std::vector<std::pair<std::string, torch::Tensor>>& dst,
    const std::vector<std::pair<std::string, torch::Tensor>>& src);

} // namespace ms::model::detail
