// servo::LanePool (lane_pool.hpp): simulate_batch()'s lanes shared across threads.

#include "problems/servo/lane_pool.hpp"

#include <algorithm>
#include <bit>
#include <ctime>
#include <cstring>
#include <type_traits>
#include <chrono>
#include <exception>
#include <stdexcept>

#include "problems/servo/scalar_simd.hpp"
#include "problems/servo/simulate_impl.hpp"

namespace tb::servo {
namespace {

constexpr int W = kPackWidth;
thread_local LanePool* tl_current = nullptr;
thread_local std::atomic<double>* tl_cost_sink = nullptr;

// CPU time of the calling thread [s].
double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

void add_cost(std::atomic<double>* sink, double cpu_seconds) {
  if (sink) sink->fetch_add(cpu_seconds, std::memory_order_relaxed);
}

}  // namespace

// One call of simulate() or run(): its gain sets' state through the levels, and its waiter.
struct LanePool::Request {
  const PlantParams* plant = nullptr;
  const ControllerParams* ctrl = nullptr;
  const SampledReference* ref = nullptr;
  const SimOptions* options = nullptr;
  std::span<const Gains> gains;
  std::uint64_t context = 0;  // LanePool::Context::id of its settings
  detail::RunPlan plan;       // the same for every valid gain set (plant, controller, reference, options)
  detail::Capture peaks;
  std::vector<SimResult> out, prev;
  std::vector<detail::LoopStats> stats;
  std::vector<detail::Capture> captures;
  std::size_t remaining = 0;  // jobs not yet finished (the request is done at 0)
  std::exception_ptr error;
  std::condition_variable done_cv;
  std::atomic<double>* cost = tl_cost_sink;  // CostSink of the thread that asked
};

namespace {

bool same_group(const auto& a, const auto& b) {
  return a.task == nullptr && b.task == nullptr && a.m == b.m && a.first == b.first && a.req->context == b.req->context;
}

// Bit for bit (not ==: -0 == 0), for the parameter structs of doubles.
template <class T>
bool same_doubles(const T& a, const T& b) {
  static_assert(std::is_trivially_copyable_v<T> && sizeof(T) % sizeof(double) == 0);
  return std::memcmp(&a, &b, sizeof(T)) == 0;
}
static_assert(sizeof(PlantParams) == 16 * sizeof(double), "PlantParams: only doubles, no padding");
static_assert(sizeof(ControllerParams) == 15 * sizeof(double), "ControllerParams: only doubles, no padding");

bool same_bits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

bool same_options(const SimOptions& a, const SimOptions& b) {
  return a.scheme == b.scheme && same_bits(a.tol, b.tol) && same_bits(a.rtol, b.rtol) && same_bits(a.ttol_s, b.ttol_s) &&
         same_bits(a.min_damping, b.min_damping) && same_bits(a.max_step_s, b.max_step_s) &&
         a.max_substeps == b.max_substeps && a.record_series == b.record_series;
}
// The scheme, five doubles, then max_substeps and record_series in one 8-byte word.
static_assert(sizeof(SimOptions) == sizeof(std::string) + 6 * sizeof(double),
              "SimOptions changed: compare its new fields in same_options");

}  // namespace

std::uint64_t LanePool::acquire_context(const PlantParams& plant, const ControllerParams& ctrl,
                                        const SimOptions& options, const SampledReference* ref) {
  for (Context& c : contexts_) {
    if (c.ref == ref && same_doubles(c.plant, plant) && same_doubles(c.ctrl, ctrl) &&
        same_options(c.options, options)) {
      ++c.users;
      return c.id;
    }
  }
  contexts_.push_back(Context{plant, ctrl, options, ref, next_context_++, 1});
  return contexts_.back().id;
}

void LanePool::release_context(std::uint64_t id) {
  const auto it = std::find_if(contexts_.begin(), contexts_.end(), [&](const Context& c) { return c.id == id; });
  if (it != contexts_.end() && --it->users == 0) contexts_.erase(it);
}

LanePool::LanePool(int workers) {
  if (workers < 1) throw std::invalid_argument("LanePool: workers must be >= 1, got " + std::to_string(workers));
  threads_.reserve(static_cast<std::size_t>(workers));
  for (int t = 0; t < workers; ++t) threads_.emplace_back([this] { work(); });
}

LanePool::~LanePool() {
  {
    const std::lock_guard lock(mutex_);
    stop_ = true;
  }
  work_cv_.notify_all();
  threads_.clear();  // joins
}

LanePool* LanePool::current() { return tl_current; }

LanePool::Use::Use(LanePool* pool) : previous_(tl_current) { tl_current = pool; }
LanePool::Use::~Use() { tl_current = previous_; }

LanePool::CostSink::CostSink(std::atomic<double>* cpu_seconds) : previous_(tl_cost_sink) { tl_cost_sink = cpu_seconds; }
LanePool::CostSink::~CostSink() { tl_cost_sink = previous_; }

LanePool::Counts LanePool::counts() const {
  const std::lock_guard lock(mutex_);
  return counts_;
}

std::vector<SimResult> LanePool::simulate(const PlantParams& plant, const ControllerParams& controller,
                                          std::span<const Gains> gains, const SampledReference& reference,
                                          const SimOptions& options) {
  const auto wall0 = std::chrono::steady_clock::now();
  if (options.record_series) {
    // The per-sample series are kept for one simulation at a time: whole tasks.
    std::vector<SimResult> out(gains.size());
    for (std::size_t i = 0; i < gains.size(); ++i) {
      run([&] { out[i] = servo::simulate(plant, controller, gains[i], reference, options); });
    }
    return out;
  }
  Request req;
  req.plant = &plant;
  req.ctrl = &controller;
  req.ref = &reference;
  req.options = &options;
  req.gains = gains;
  const std::size_t n = gains.size();
  req.out.resize(n);
  req.prev.resize(n);
  req.stats.resize(n);
  req.captures.resize(n);
  std::vector<std::size_t> valid;
  for (std::size_t i = 0; i < n; ++i) {
    const detail::RunPlan plan = detail::plan_run(plant, controller, gains[i], reference, options, req.out[i]);
    if (plan.ok) {
      if (valid.empty()) req.plan = plan;
      valid.push_back(i);
    }
  }
  if (valid.empty()) return std::move(req.out);
  req.peaks = detail::peak_speed_samples(reference);
  {
    std::unique_lock lock(mutex_);
    req.context = acquire_context(plant, controller, options, &reference);
    req.remaining = valid.size();
    for (std::size_t i : valid) queue_.push_back(Job{&req, i, req.plan.ls.m, true, nullptr});
    work_cv_.notify_all();
    req.done_cv.wait(lock, [&] { return req.remaining == 0; });
    release_context(req.context);
  }
  if (req.error) std::rethrow_exception(req.error);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  for (std::size_t i : valid) req.out[i].sim_seconds = wall / static_cast<double>(valid.size());
  return std::move(req.out);
}

void LanePool::run(const std::function<void()>& fn) {
  Request req;
  {
    std::unique_lock lock(mutex_);
    req.remaining = 1;
    queue_.push_back(Job{&req, 0, 0, false, &fn});
    work_cv_.notify_one();
    req.done_cv.wait(lock, [&] { return req.remaining == 0; });
  }
  if (req.error) std::rethrow_exception(req.error);
}

std::vector<LanePool::Job> LanePool::next_pack() {
  std::vector<Job> pack;
  if (queue_.empty()) return pack;
  auto take = [&](std::size_t first) {
    const Job key = queue_[first];
    pack.push_back(key);
    std::size_t kept = first;  // compacts the queue in place, keeping its order
    for (std::size_t k = first + 1; k < queue_.size(); ++k) {
      if (static_cast<int>(pack.size()) < W && same_group(queue_[k], key)) {
        pack.push_back(queue_[k]);
      } else {
        queue_[kept++] = queue_[k];
      }
    }
    queue_.resize(kept);
    if (first == 0) passed_over_ = 0;
  };
  auto group_size = [&](std::size_t first) {
    int count = 0;
    for (std::size_t k = first; k < queue_.size() && count < W; ++k) count += same_group(queue_[k], queue_[first]);
    return count;
  };
  const Job& oldest = queue_.front();
  if (oldest.task) {
    pack.push_back(oldest);
    queue_.pop_front();
    passed_over_ = 0;
    return pack;
  }
  if (group_size(0) >= W || passed_over_ >= kMaxPassOver) {
    take(0);
    return pack;
  }
  // Else the oldest group that fills a pack; without one, the cheapest group (fewest substeps),
  // so that the costly levels wait to fill while the cheap ones move on.
  std::size_t cheapest = 0;
  for (std::size_t k = 1; k < queue_.size(); ++k) {
    if (queue_[k].task) continue;
    bool seen = false;  // a group is judged at its oldest job
    for (std::size_t e = 0; e < k && !seen; ++e) seen = same_group(queue_[e], queue_[k]);
    if (seen) continue;
    if (group_size(k) >= W) {
      ++passed_over_;
      take(k);
      return pack;
    }
    if (queue_[k].m < queue_[cheapest].m) cheapest = k;
  }
  if (cheapest != 0) ++passed_over_;
  take(cheapest);
  return pack;
}

void LanePool::work() {
  std::unique_lock lock(mutex_);
  for (;;) {
    work_cv_.wait(lock, [&] { return stop_ || !queue_.empty(); });
    if (stop_ && queue_.empty()) return;
    const std::vector<Job> pack = next_pack();
    lock.unlock();
    const double cpu0 = thread_cpu_seconds();
    if (pack.front().task) {
      std::exception_ptr error;
      try {
        (*pack.front().task)();
      } catch (...) {
        error = std::current_exception();
      }
      add_cost(pack.front().req->cost, thread_cpu_seconds() - cpu0);
      lock.lock();
      ++counts_.tasks;
      Request& req = *pack.front().req;
      req.error = error;
      finish(req);
      continue;
    }
    run_pack(pack, cpu0);
    lock.lock();
  }
}

void LanePool::finish(Request& req) {
  if (--req.remaining == 0) req.done_cv.notify_all();
}

void LanePool::run_pack(const std::vector<Job>& pack, double cpu0) {
  const Request& r0 = *pack.front().req;
  const std::size_t n = pack.size();
  std::vector<Job> follow;  // the next levels to queue
  std::vector<Request*> done;
  std::exception_ptr error;
  try {
    alignas(64) double kp[W], kd[W], lam[W];
    SimResult lane_res[W];
    detail::LoopStats lane_stats[W];
    detail::Capture lane_cap[W];
    for (int j = 0; j < W; ++j) {
      // Lanes past the pack's jobs repeat its last gain set; their results are dropped.
      const Job& job = pack[std::min<std::size_t>(static_cast<std::size_t>(j), n - 1)];
      const Gains& g = job.req->gains[job.i];
      kp[j] = g.Kp_1s;
      kd[j] = g.Kd_Nsm;
      lam[j] = g.lambda_1s;
      lane_res[j] = job.req->out[job.i];
      lane_cap[j] = job.req->peaks;
    }
    const GainSet<Pack> gains{Pack::load_aligned(kp), Pack::load_aligned(kd), Pack::load_aligned(lam)};
    detail::LoopSettings ls = r0.plan.ls;
    const bool first = pack.front().first;
    if (!first) {
      ls.tol = 0.0;
      ls.m = pack.front().m;
    }
    detail::LoopMetrics<Pack> lm;
    detail::run_lanes<Pack>(*r0.plant, *r0.ctrl, gains, *r0.ref, ls, false, lane_res, lane_stats, lm, nullptr,
                            first ? lane_cap : nullptr);
    // Each job's own decisions, exactly as simulate() takes them.
    for (std::size_t j = 0; j < n; ++j) {
      const Job& job = pack[j];
      Request& req = *job.req;
      const std::size_t i = job.i;
      const detail::RunPlan& plan = req.plan;
      bool more = false;
      int next_m = std::min(2 * job.m, plan.m_max);
      if (first) {
        req.out[i] = std::move(lane_res[j]);
        req.stats[i] = lane_stats[j];
        req.captures[i] = lane_cap[j];
        if (detail::needs_check(*req.plant, *req.ctrl, req.gains[i], *req.ref, plan, req.stats[i], req.captures[i],
                                req.out[i])) {
          req.out[i].unresolved = true;
          req.prev[i] = req.out[i];
          more = plan.ls.m < plan.m_max;
          next_m = detail::first_refinement(plan, req.stats[i]);
        }
      } else {
        req.stats[i] = lane_stats[j];
        more =
            !detail::accept_refinement(*req.options, plan.m_max, req.out[i], req.prev[i], std::move(lane_res[j]),
                                       req.stats[i]) &&
            job.m < plan.m_max;
      }
      if (more) {
        follow.push_back(Job{&req, i, next_m, false, nullptr});
      } else {
        done.push_back(&req);
      }
    }
  } catch (...) {
    error = std::current_exception();
  }
  // Before finish(): a finished request's waiter may destroy it (and its sink may go with the run).
  const double share = (thread_cpu_seconds() - cpu0) / static_cast<double>(n);
  for (const Job& job : pack) add_cost(job.req->cost, share);
  const std::lock_guard lock(mutex_);
  ++counts_.packs;
  counts_.lanes_used += n;
  counts_.pack_substeps += static_cast<std::uint64_t>(pack.front().m) * W;
  counts_.lane_substeps += static_cast<std::uint64_t>(pack.front().m) * n;
  if (error) {
    // Nothing of this pack is trusted: its jobs end, and their requests rethrow.
    for (const Job& job : pack) {
      job.req->error = error;
      finish(*job.req);
    }
    return;
  }
  for (const Job& job : follow) queue_.push_back(job);
  if (!follow.empty()) work_cv_.notify_all();
  for (Request* req : done) finish(*req);
}

}  // namespace tb::servo
