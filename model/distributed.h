#pragma once
// Data-parallel training over several processes (`motionstyle train ... --distributed`): where this
// process stands (rank, world size, rendezvous address) from the launcher's environment, and a
// process group over LibTorch's Gloo backend. No torch here: the group lives in model/distributed.cpp.
//
// The scheme: every rank draws the same global batch from the same seeded generators and takes its
// own slice of it (rank r takes items [r B/W, (r+1) B/W)); gradients are averaged over the ranks
// after every backward pass, so W ranks of B/W items each step like one process with B items.
// Rank 0 writes the checkpoints and the log.

#include "io/error.h"

#include <memory>
#include <string>
#include <vector>

namespace ms::model {

struct DistributedEnv {
    int rank = 0;
    int worldSize = 1;
    int localRank = 0;
    std::string masterAddr; // rank 0's address: it serves the rendezvous store
    int masterPort = 0;
    std::string launcher; // "torchrun" or "slurm": which variables were read
};

// Reads RANK, WORLD_SIZE, MASTER_ADDR, MASTER_PORT (and LOCAL_RANK) as torchrun sets them, or else
// srun's SLURM_PROCID and SLURM_NTASKS with the address from MASTER_ADDR, the first node of
// SLURM_STEP_NODELIST / SLURM_JOB_NODELIST or SLURM_LAUNCH_NODE_IPADDR, and the port from MASTER_PORT
// or SLURM_JOB_ID. An incomplete or malformed set is an error naming the variable.
Result<DistributedEnv> distributedEnvFromEnvironment();

// The first host of a Slurm host list: "node[03-05,9],gpu1" -> "node03".
std::string firstSlurmHost(const std::string& hostList);

// A joined process group. Every call is collective: all ranks make the same calls in the same order.
// A peer that does not answer within the timeout makes the call throw std::runtime_error (the
// training loops turn it into an error result).
class ProcessGroup
{
public:
    // Rendezvous through a TCP store served by rank 0 at env.masterAddr:masterPort; fails with a clear
    // error when a peer does not arrive within timeoutSeconds.
    static Result<std::shared_ptr<ProcessGroup>> join(const DistributedEnv& env, double timeoutSeconds);

    ~ProcessGroup();
    ProcessGroup(const ProcessGroup&) = delete;
    ProcessGroup& operator=(const ProcessGroup&) = delete;

    int rank() const;
    int worldSize() const;
    const DistributedEnv& env() const;

    // Element-wise sums over the ranks, in place (float64 on the wire).
    void allreduceSum(std::vector<double>& values);
    double allreduceMean(double value);
    // True when any rank passes true (e.g. a stop request seen by one rank only).
    bool any(bool flag);
    void barrier();

    // Time spent in collectives since the last call (seconds) and how many were made: for the log.
    double takeCollectiveSeconds(int* calls = nullptr);

    struct Impl; // torch inside (model/distributed.cpp, model/distributed_impl.h)
    Impl& impl() { return *m_impl; }

private:
    explicit ProcessGroup(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> m_impl;
};

} // namespace ms::model
