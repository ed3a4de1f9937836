#pragma once
// Internal: the collectives on tensors used by the training loops. Torch inside: included only by
// model/*.cpp.

#include "model/distributed.h"

#include <torch/torch.h>

#include <string>
#include <utility>
#include <vector>

namespace ms::model::detail {

// The items [first, second) of a global batch of `batch` items that this rank trains on (all of them
// without a group). The batch must be a multiple of the world size (checked by the training loops).
std::pair<int, int> shardOf(int batch, const ProcessGroup* group);

// Rank 0's values into every rank's tensors (identical shapes on all ranks), e.g. the parameters at
// the start, so that every rank steps from the same weights.
void broadcastFromRank0(ProcessGroup& group, const std::vector<torch::Tensor>& tensors);

// Every parameter's gradient becomes its mean over the ranks (a missing gradient counts as zeros),
// and so does each of `means` (e.g. this rank's losses). One flat buffer and one allreduce per call.
void averageGradients(ProcessGroup& group, const std::vector<torch::Tensor>& parameters, std::vector<double>& means);

// "  allreduce 3.1 ms/step" for a progress line over `steps` steps (the time in collectives since the
// last call); empty without a group.
std::string collectiveNote(ProcessGroup* group, int steps);

} // namespace ms::model::detail
