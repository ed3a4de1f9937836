// The launcher's environment and a Gloo process group over a c10d TCP store.

#include "model/distributed_impl.h"

#include <torch/csrc/distributed/c10d/ProcessGroupGloo.hpp>
#include <torch/csrc/distributed/c10d/TCPStore.hpp>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <optional>

namespace ms::model {

namespace {

std::optional<std::string> variable(const char* name)
{
    const char* v = std::getenv(name);
    if (!v)
        return std::nullopt;
    return std::string(v);
}

Result<int> integerVariable(const char* name, const std::string& value, long long min, long long max)
{
    // An empty value must not become 0: an empty port is port 0, and both ranks would wait forever.
    if (value.empty())
        return makeError(Error::Kind::Usage, std::string(name) + " is set but empty");
    char* end = nullptr;
    errno = 0;
    const long long v = std::strtoll(value.c_str(), &end, 10);
    if (errno != 0 || !end || *end != '\0' || v < min || v > max)
        return makeError(Error::Kind::Usage,
            std::string(name) + " is '" + value + "', not an integer from " + std::to_string(min) + " to "
                + std::to_string(max));
    return int(v);
}

Status checkRank(DistributedEnv& env, const char* rankName, const char* worldName)
{
    if (env.rank >= env.worldSize)
        return makeError(Error::Kind::Usage,
            std::string(rankName) + " is " + std::to_string(env.rank) + " but " + worldName + " is "
                + std::to_string(env.worldSize) + ": ranks go from 0 to " + std::to_string(env.worldSize - 1));
    return Ok {};
}

bool isLoopback(const std::string& host)
{
    return host == "localhost" || host.rfind("127.", 0) == 0 || host == "::1";
}

} // namespace

std::string firstSlurmHost(const std::string& list)
{
    // The first entry ends at a comma outside brackets; "prefix[03-05,9]suffix" keeps the first number.
    std::string host;
    bool inBrackets = false, tookNumber = false;
    for (char c : list) {
        if (!inBrackets && c == ',')
            break;
        if (c == '[') {
            inBrackets = true;
            tookNumber = false;
            continue;
        }
        if (c == ']') {
            inBrackets = false;
            continue;
        }
        if (inBrackets) {
            if (c == ',' || c == '-')
                tookNumber = true;
            if (!tookNumber)
                host += c;
            continue;
        }
        host += c;
    }
    return host;
}

Result<DistributedEnv> distributedEnvFromEnvironment()
{
    DistributedEnv env;
    const std::optional<std::string> rank = variable("RANK"), world = variable("WORLD_SIZE");
    const std::optional<std::string> procId = variable("SLURM_PROCID"), tasks = variable("SLURM_NTASKS");
    const char* const needs = "--distributed needs RANK, WORLD_SIZE, MASTER_ADDR and MASTER_PORT (as torchrun sets "
                              "them) or srun's SLURM_PROCID and SLURM_NTASKS";
    auto readPort = [&](const std::string& value) -> Status {
        Result<int> port = integerVariable("MASTER_PORT", value, 1, 65535);
        if (!port)
            return port.error();
        env.masterPort = *port;
        return Ok {};
    };

    if (rank || world) { // torchrun style (also inside a Slurm job: the more specific setting wins)
        env.launcher = "torchrun";
        std::string missing;
        for (const char* name : { "RANK", "WORLD_SIZE", "MASTER_ADDR", "MASTER_PORT" })
            if (!variable(name))
                missing += std::string(missing.empty() ? "" : ", ") + name;
        if (!missing.empty())
            return makeError(Error::Kind::Usage, std::string(needs) + "; " + missing + " not set");
        Result<int> r = integerVariable("RANK", *rank, 0, 1 << 20);
        if (!r)
            return r.error();
        Result<int> w = integerVariable("WORLD_SIZE", *world, 1, 1 << 20);
        if (!w)
            return w.error();
        env.rank = *r;
        env.worldSize = *w;
        if (Status st = checkRank(env, "RANK", "WORLD_SIZE"); !st)
            return st.error();
        env.masterAddr = *variable("MASTER_ADDR");
        if (env.masterAddr.empty())
            return makeError(Error::Kind::Usage, "MASTER_ADDR is set but empty");
        if (Status st = readPort(*variable("MASTER_PORT")); !st)
            return st.error();
        if (const std::optional<std::string> local = variable("LOCAL_RANK")) {
            Result<int> l = integerVariable("LOCAL_RANK", *local, 0, 1 << 20);
            if (!l)
                return l.error();
            env.localRank = *l;
        }
        return env;
    }

    if (procId || tasks) {
        env.launcher = "slurm";
        if (!procId || !tasks)
            return makeError(Error::Kind::Usage,
                std::string(needs) + "; " + (procId ? "SLURM_NTASKS" : "SLURM_PROCID") + " not set");
        Result<int> r = integerVariable("SLURM_PROCID", *procId, 0, 1 << 20);
        if (!r)
            return r.error();
        Result<int> w = integerVariable("SLURM_NTASKS", *tasks, 1, 1 << 20);
        if (!w)
            return w.error();
        env.rank = *r;
        env.worldSize = *w;
        if (Status st = checkRank(env, "SLURM_PROCID", "SLURM_NTASKS"); !st)
            return st.error();
        if (const std::optional<std::string> local = variable("SLURM_LOCALID")) {
            Result<int> l = integerVariable("SLURM_LOCALID", *local, 0, 1 << 20);
            if (!l)
                return l.error();
            env.localRank = *l;
        }
        // Rank 0 runs on the first node of the step (srun's block and cyclic distributions). A step
        // on one node needs no name at all; srun's own address is only a last resort, since srun may
        // run on a login node that holds no rank.
        const std::optional<std::string> addr = variable("MASTER_ADDR");
        const std::optional<std::string> nodes = variable("SLURM_STEP_NUM_NODES");
        const std::optional<std::string> stepList = variable("SLURM_STEP_NODELIST");
        const std::optional<std::string> jobList = variable("SLURM_JOB_NODELIST");
        const std::optional<std::string> launch = variable("SLURM_LAUNCH_NODE_IPADDR");
        if (addr && !addr->empty())
            env.masterAddr = *addr;
        else if (nodes && *nodes == "1")
            env.masterAddr = "127.0.0.1";
        else if (stepList && !stepList->empty())
            env.masterAddr = firstSlurmHost(*stepList);
        else if (jobList && !jobList->empty())
            env.masterAddr = firstSlurmHost(*jobList);
        else if (launch && !launch->empty())
            env.masterAddr = *launch;
        else
            return makeError(Error::Kind::Usage,
                "--distributed under Slurm found no address for rank 0: set MASTER_ADDR (SLURM_STEP_NODELIST, "
                "SLURM_JOB_NODELIST and SLURM_LAUNCH_NODE_IPADDR are not set)");
        if (const std::optional<std::string> port = variable("MASTER_PORT")) {
            if (Status st = readPort(*port); !st)
                return st.error();
        } else {
            // Derived from the job (and step), so that every rank of a step agrees without talking:
            // 20000-29999, below Linux's ephemeral ports; 10 steps of 1000 consecutive jobs differ.
            const std::optional<std::string> job = variable("SLURM_JOB_ID");
            if (!job)
                return makeError(
                    Error::Kind::Usage, "--distributed under Slurm needs MASTER_PORT or SLURM_JOB_ID for its port");
            Result<int> id = integerVariable("SLURM_JOB_ID", *job, 0, 2147483647);
            if (!id)
                return id.error();
            int stepId = 0;
            if (const std::optional<std::string> step = variable("SLURM_STEP_ID")) {
                Result<int> s = integerVariable("SLURM_STEP_ID", *step, 0, 2147483647);
                if (s) // the batch step's id is a large sentinel on some versions: any value is fine
                    stepId = *s;
            }
            env.masterPort = 20000 + (*id % 1000) * 10 + stepId % 10;
        }
        return env;
    }
    return makeError(Error::Kind::Usage,
        std::string(needs)
            + "; none of them is set (start one process per rank "
              "with torchrun-style variables, or under srun)");
}

struct ProcessGroup::Impl {
    DistributedEnv env;
    c10::intrusive_ptr<c10d::TCPStore> store;
    c10::intrusive_ptr<c10d::ProcessGroupGloo> group;
    double collectiveSeconds = 0;
    int collectiveCalls = 0;

    // Runs one collective on `tensors` and waits for it, timing it for the log.
    // A failed collective (a peer gone or stalled past the timeout) throws std::runtime_error with
    // a message for the user: c10's own carries a stack trace.
    template <class F> void run(F&& start)
    {
        const auto t0 = std::chrono::steady_clock::now();
        try {
            c10::intrusive_ptr<c10d::Work> work = start();
            work->wait();
        } catch (const c10::Error& e) {
            throw std::runtime_error(failure(e.what_without_backtrace()));
        } catch (const std::exception& e) {
            throw std::runtime_error(failure(e.what()));
        }
        collectiveSeconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        ++collectiveCalls;
    }
    std::string failure(const std::string& what) const
    {
        return "a collective with the other ranks failed (one stopped, or did not answer within the timeout: "
               "see --dist-timeout): "
            + what;
    }
    void allreduce(torch::Tensor& t)
    {
        std::vector<torch::Tensor> v { t };
        run([&] { return group->allreduce(v); });
    }
};

ProcessGroup::ProcessGroup(std::unique_ptr<Impl> impl)
    : m_impl(std::move(impl))
{ }

ProcessGroup::~ProcessGroup() = default;

Result<std::shared_ptr<ProcessGroup>> ProcessGroup::join(const DistributedEnv& env, double timeoutSeconds)
{
    if (env.masterPort < 1 || env.masterPort > 65535)
        return makeError(
            Error::Kind::Usage, "the rendezvous port " + std::to_string(env.masterPort) + " is out of range");
    if (!(timeoutSeconds > 0))
        return makeError(Error::Kind::Usage, "the distributed timeout must be positive");
    auto impl = std::make_unique<Impl>();
    impl->env = env;
    const auto timeout = std::chrono::milliseconds(std::int64_t(timeoutSeconds * 1000.0));
    const std::string where = env.masterAddr + ":" + std::to_string(env.masterPort);
    const std::string who = "rank " + std::to_string(env.rank) + " of " + std::to_string(env.worldSize);
    // Rank 0 serves the store and waits there for the others; the others wait for rank 0. A missing
    // peer shows up here or, once the store is up, while the Gloo group connects.
    auto rendezvousFailed = [&](const std::string& what) {
        return who + ": the rendezvous at " + where + " failed within " + std::to_string(int(timeoutSeconds + 0.5))
            + " s (" + (env.rank == 0 ? "not every rank arrived" : "rank 0 was not reachable")
            + "; see --dist-timeout): " + what;
    };
    try {
        c10d::TCPStoreOptions so;
        so.port = std::uint16_t(env.masterPort);
        so.isServer = env.rank == 0;
        so.numWorkers = std::size_t(env.worldSize);
        so.waitWorkers = true; // rank 0 waits until every rank has connected (or the timeout)
        so.timeout = timeout;
        impl->store = c10::make_intrusive<c10d::TCPStore>(env.masterAddr, so);
    } catch (const c10::Error& e) {
        return makeError(Error::Kind::Io, rendezvousFailed(e.what_without_backtrace()));
    } catch (const std::exception& e) {
        return makeError(Error::Kind::Io, rendezvousFailed(e.what()));
    }
    try {
        auto options = c10d::ProcessGroupGloo::Options::create(timeout);
        // GLOO_SOCKET_IFNAME picks the network interface between nodes, as in PyTorch; a group on one
        // machine stays on loopback.
        if (const std::optional<std::string> ifname = variable("GLOO_SOCKET_IFNAME"); ifname && !ifname->empty())
            options->devices.push_back(c10d::ProcessGroupGloo::createDeviceForInterface(*ifname));
        else if (isLoopback(env.masterAddr))
            options->devices.push_back(c10d::ProcessGroupGloo::createDeviceForHostname("127.0.0.1"));
        else
            options->devices.push_back(c10d::ProcessGroupGloo::createDefaultDevice());
        impl->group = c10::make_intrusive<c10d::ProcessGroupGloo>(impl->store, env.rank, env.worldSize, options);
    } catch (const c10::Error& e) {
        return makeError(Error::Kind::Io, rendezvousFailed(e.what_without_backtrace()));
    } catch (const std::exception& e) {
        return makeError(Error::Kind::Io, rendezvousFailed(e.what()));
    }
    return std::shared_ptr<ProcessGroup>(new ProcessGroup(std::move(impl)));
}

int ProcessGroup::rank() const
{
    return m_impl->env.rank;
}

int ProcessGroup::worldSize() const
{
    return m_impl->env.worldSize;
}

const DistributedEnv& ProcessGroup::env() const
{
    return m_impl->env;
}

void ProcessGroup::allreduceSum(std::vector<double>& values)
{
    if (values.empty())
        return;
    torch::Tensor t = torch::from_blob(values.data(), { std::int64_t(values.size()) }, torch::kFloat64).clone();
    m_impl->allreduce(t);
    std::memcpy(values.data(), t.data_ptr<double>(), values.size() * sizeof(double));
}

double ProcessGroup::allreduceMean(double value)
{
    std::vector<double> v { value };
    allreduceSum(v);
    return v[0] / worldSize();
}

bool ProcessGroup::any(bool flag)
{
    std::vector<double> v { flag ? 1.0 : 0.0 };
    allreduceSum(v);
    return v[0] > 0;
}

void ProcessGroup::barrier()
{
    m_impl->run([&] { return m_impl->group->barrier(); });
}

double ProcessGroup::takeCollectiveSeconds(int* calls)
{
    const double s = m_impl->collectiveSeconds;
    if (calls)
        *calls = m_impl->collectiveCalls;
    m_impl->collectiveSeconds = 0;
    m_impl->collectiveCalls = 0;
    return s;
}

namespace detail {

Result<RankShare> shareBatch(int batch, const ProcessGroup* group, bool pairs, const std::string& what)
{
    RankShare share;
    share.world = group ? group->worldSize() : 1;
    share.leader = !group || group->rank() == 0;
    if (batch % ((pairs ? 2 : 1) * share.world) != 0)
        return makeError(Error::Kind::Usage,
            what + " (" + std::to_string(batch) + ") must be a multiple of "
                + (pairs ? "twice the number of ranks (" + std::to_string(share.world)
                            + "): each rank's part is swapped in pairs"
                         : "the number of ranks (" + std::to_string(share.world) + ")"));
    const int per = batch / share.world;
    const int rank = group ? group->rank() : 0;
    share.begin = rank * per;
    share.end = (rank + 1) * per;
    return share;
}

std::string collectiveNote(ProcessGroup* group, int steps)
{
    if (!group || steps <= 0)
        return {};
    char buf[64];
    std::snprintf(buf, sizeof buf, "  allreduce %.1f ms/step", 1000.0 * group->takeCollectiveSeconds() / steps);
    return buf;
}

void broadcastFromRank0(ProcessGroup& group, const std::vector<torch::Tensor>& tensors)
{
    torch::NoGradGuard guard;
    std::vector<torch::Tensor> parts;
    for (const torch::Tensor& t : tensors)
        parts.push_back(t.detach().reshape(-1).to(torch::kFloat32));
    std::vector<torch::Tensor> flat { torch::cat(parts) };
    group.impl().run([&] { return group.impl().group->broadcast(flat); });
    std::int64_t offset = 0;
    for (const torch::Tensor& t : tensors) {
        const std::int64_t n = t.numel();
        t.copy_(flat[0].slice(0, offset, offset + n).view(t.sizes()));
        offset += n;
    }
}

void averageGradients(ProcessGroup& group, const std::vector<torch::Tensor>& parameters, std::vector<double>& means)
{
    torch::NoGradGuard guard;
    std::vector<torch::Tensor> parts;
    parts.reserve(parameters.size() + 1);
    for (const torch::Tensor& p : parameters) {
        torch::Tensor& g = const_cast<torch::Tensor&>(p).mutable_grad();
        if (!g.defined())
            g = torch::zeros_like(p);
        parts.push_back(g.reshape(-1));
    }
    parts.push_back(torch::tensor(means, torch::kFloat64).to(torch::kFloat32));
    torch::Tensor flat = torch::cat(parts);
    group.impl().allreduce(flat);
    flat.div_(double(group.worldSize()));
    std::int64_t offset = 0;
    for (const torch::Tensor& p : parameters) {
        const std::int64_t n = p.numel();
        const_cast<torch::Tensor&>(p).mutable_grad().copy_(flat.slice(0, offset, offset + n).view(p.sizes()));
        offset += n;
    }
    for (std::size_t i = 0; i < means.size(); ++i)
        means[i] = flat[offset + std::int64_t(i)].item<double>();
}

} // namespace detail

} // namespace ms::model
