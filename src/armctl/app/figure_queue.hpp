#pragma once
/// @file
/// Figures drawn in the background: `armctl reproduce` hands each run's drawing (gnuplot child
/// processes) to a FigureQueue and simulates the next scenario meanwhile. Up to `workers` drawings
/// run at once, started in the order they were submitted; their figures and errors are taken back
/// in that order, so whatever a caller builds from them (the report, the error it stops on) is the
/// same as when each was drawn right after its run.
#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <future>
#include <mutex>
#include <thread>
#include <vector>

#include "armctl/app/figures.hpp"

namespace armctl::app {

/// Drawings run by worker threads in submission order, their results taken back by ticket.
/// Thread safety: submit, ready, failed and take may be called from one thread (the owner); the
/// drawings run on the workers.
class FigureQueue {
 public:
  /// One drawing: draws its figures (may throw; the error is kept for take()).
  using Draw = std::function<std::vector<Figure>()>;
  /// Starts `workers` worker threads (at least one).
  explicit FigureQueue(unsigned workers);
  /// Waits for the drawings that started; the others are dropped.
  ~FigureQueue();
  FigureQueue(const FigureQueue&) = delete;             ///< not copyable
  FigureQueue& operator=(const FigureQueue&) = delete;  ///< not copyable

  /// Queues `draw`; returns its ticket: 0, 1, 2, ... in submission order.
  std::size_t submit(Draw draw);
  /// Whether drawing `ticket` has finished (drawn or failed): take() then returns at once.
  bool ready(std::size_t ticket) const;
  /// Whether some drawing threw.
  bool failed() const { return failed_; }
  /// The figures of drawing `ticket`, waiting for it.
  /// @throws whatever the drawing threw
  std::vector<Figure> take(std::size_t ticket);

 private:
  void work(std::stop_token stop);
  std::mutex mutex_;
  std::condition_variable_any wake_;
  std::deque<std::packaged_task<std::vector<Figure>()>> pending_;
  std::vector<std::future<std::vector<Figure>>> results_;  // by ticket
  std::atomic<bool> failed_{false};
  std::vector<std::jthread> workers_;  // last: stopped and joined first
};

/// Drawings at once for `requested` (0: one per core of the machine).
unsigned figure_workers(int requested);

}  // namespace armctl::app
