#pragma once
// Internal: the collectives on tensors used by the training loops. Torch inside: included only by
// model/*.cpp.

#include "model/distributed.h"

#include <torch/torch.h>

#include <string>
#include <utility>
#include <vector>

namespace ms::model::detail {

// This process's part of a training run (without a group: all of it).
struct RankShare {
    int world = 1;
    bool leader = true; // rank 0: writes the model, its checkpoints and the log
    int begin = 0, end = 0; // the items [begin, end) of every global batch that this rank trains on
};
// Fails unless `batch` splits evenly into `pairs ? 2 : 1` x world-size parts (the stylizer swaps each
// rank's items in pairs). `what` names the batch in the message ("the batch", "the stylizer's batch").
Result<RankShare> shareBatch(int batch, const ProcessGroup* group, bool pairs, const std::string& what);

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
