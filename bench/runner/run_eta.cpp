// tb::cli::CampaignEta (run_eta.hpp).

#include "bench/runner/run_eta.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace tb::cli {
namespace {

double cpu_seconds_of(clockid_t clock) {
  timespec t{};
  if (clock_gettime(clock, &t) != 0) return 0.0;
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

}  // namespace

CampaignEta::CampaignEta(std::vector<std::size_t> pair, std::vector<std::size_t> problem, std::vector<double> budget_eq,
                         int workers)
    : pair_(std::move(pair)),
      problem_(std::move(problem)),
      budget_eq_(std::move(budget_eq)),
      finished_(pair_.size(), 0),
      slots_(static_cast<std::size_t>(std::max(workers, 1))) {
  if (problem_.size() != pair_.size() || budget_eq_.size() != pair_.size()) {
    throw std::logic_error("CampaignEta: pair, problem and budget_eq differ in length");
  }
  const auto count = [](const std::vector<std::size_t>& ids) {
    return ids.empty() ? std::size_t{0} : *std::max_element(ids.begin(), ids.end()) + 1;
  };
  pair_done_.resize(count(pair_));
  problem_done_.resize(count(problem_));
}

CampaignEta::Meter& CampaignEta::start(int w, std::size_t k) {
  const std::lock_guard lock(mutex_);
  Slot& s = slots_.at(static_cast<std::size_t>(w));
  clockid_t clock{};
  if (pthread_getcpuclockid(pthread_self(), &clock) != 0) clock = CLOCK_THREAD_CPUTIME_ID;
  s.clock = clock;
  s.thread_cpu0 = cpu_seconds_of(clock);
  s.run = k;
  s.meter.equivalents.store(0.0, std::memory_order_relaxed);
  s.meter.pool_cpu_seconds.store(0.0, std::memory_order_relaxed);
  s.active = true;
  return s.meter;
}

double CampaignEta::slot_cpu(const Slot& s) const {
  return std::max(0.0, cpu_seconds_of(s.clock) - s.thread_cpu0) + s.meter.pool_cpu_seconds.load(std::memory_order_relaxed);
}

void CampaignEta::finish(int w) {
  const std::lock_guard lock(mutex_);
  Slot& s = slots_.at(static_cast<std::size_t>(w));
  if (!s.active) return;
  const double cpu = slot_cpu(s);
  const double eq = s.meter.equivalents.load(std::memory_order_relaxed);
  for (Sums* sums : {&pair_done_[pair_[s.run]], &problem_done_[problem_[s.run]], &all_done_}) {
    sums->runs += 1.0;
    sums->cpu += cpu;
    sums->eq += eq;
  }
  finished_[s.run] = 1;
  s.active = false;
}

double CampaignEta::seconds_left() const {
  const std::lock_guard lock(mutex_);
  // The runs in flight: CPU time and equivalents so far.
  struct Flight {
    std::size_t run;
    double cpu, eq;
  };
  std::vector<Flight> flights;
  Sums all_seen = all_done_;
  for (const Slot& s : slots_) {
    if (!s.active) continue;
    flights.push_back({s.run, slot_cpu(s), s.meter.equivalents.load(std::memory_order_relaxed)});
    all_seen.cpu += flights.back().cpu;
    all_seen.eq += flights.back().eq;
  }
  if (all_seen.eq <= 0.0 || all_seen.cpu <= 0.0) return -1.0;
  const auto per_eq = [](const Sums& s) { return s.eq > 0.0 && s.cpu > 0.0 ? s.cpu / s.eq : -1.0; };
  const double all_mean_eq = all_done_.runs > 0 ? all_done_.eq / all_done_.runs : -1.0;
  // A run's expected evaluation equivalents: its pair's finished mean, else its budget, else its
  // problem's or every run's finished mean.
  const auto expected_eq = [&](std::size_t k) {
    const Sums& pd = pair_done_[pair_[k]];
    const Sums& qd = problem_done_[problem_[k]];
    if (pd.runs > 0) return pd.eq / pd.runs;
    if (budget_eq_[k] > 0.0) return budget_eq_[k];
    return qd.runs > 0 ? qd.eq / qd.runs : all_mean_eq;
  };
  // CPU time per equivalent seen on the pair (finished and in flight), the problem, all runs.
  std::vector<Sums> pair_seen = pair_done_, problem_seen = problem_done_;
  for (const Flight& f : flights) {
    for (Sums* sums : {&pair_seen[pair_[f.run]], &problem_seen[problem_[f.run]]}) {
      sums->cpu += f.cpu;
      sums->eq += f.eq;
    }
  }
  const auto rate_of = [&](std::size_t k) {
    double c = per_eq(pair_seen[pair_[k]]);
    if (c < 0) c = per_eq(problem_seen[problem_[k]]);
    return c < 0 ? per_eq(all_seen) : c;
  };
  // A run in flight costs, for the equivalents it has left, the CPU time per equivalent of its pair's
  // finished runs; before any has finished, its own (once it has done a tenth of them: a converging
  // solver's points simulate to the end and cost more than its first ones), else the rate seen so far.
  double left = 0.0, longest = 0.0;
  std::vector<char> in_flight(pair_.size(), 0);
  std::vector<Sums> pair_projected = pair_done_;  // finished runs, and those in flight at their projected totals
  for (const Flight& f : flights) {
    in_flight[f.run] = 1;
    const double eq = std::max(expected_eq(f.run), f.eq);
    const Sums& pd = pair_done_[pair_[f.run]];
    const double rate = pd.runs > 0 ? per_eq(pd) : eq > 0.0 && f.eq >= 0.1 * eq ? f.cpu / f.eq : rate_of(f.run);
    // Not less than what its pair's finished runs cost on average, less what it has cost.
    const double rest = std::max(std::max(0.0, eq - f.eq) * rate, pd.runs > 0 ? pd.cpu / pd.runs - f.cpu : 0.0);
    left += rest;
    longest = std::max(longest, rest);
    Sums& pp = pair_projected[pair_[f.run]];
    pp.runs += 1.0;
    pp.cpu += f.cpu + rest;
    pp.eq += eq;
  }
  // A pending run costs its pair's mean over the finished runs and those in flight (projected: the runs
  // that finish first are the cheap ones), else its expected equivalents at the rate seen.
  for (std::size_t k = 0; k < pair_.size(); ++k) {
    if (finished_[k] || in_flight[k]) continue;
    const Sums& pp = pair_projected[pair_[k]];
    double cost = 0.0;
    if (pp.runs > 0) {
      cost = pp.cpu / pp.runs;
    } else {
      const double eq = expected_eq(k);
      if (eq > 0.0) cost = eq * rate_of(k);
    }
    left += cost;
    longest = std::max(longest, cost);
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  if (wall <= 0.0) return -1.0;
  // At the sitting's rate, but not shorter than the costliest run left on one core: a run's own
  // simulations, one after the other, use one core at a time.
  return std::max(left / (all_seen.cpu / wall), longest);
}

}  // namespace tb::cli
