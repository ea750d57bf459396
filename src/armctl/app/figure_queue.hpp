#pragma once
// Figures drawn in the background: `armctl reproduce` hands each run's drawing (gnuplot child
// processes) to a FigureQueue and simulates the next scenario meanwhile. Up to `workers` drawings
// run at once, started in the order they were submitted; their figures and errors are taken back
// in that order, so whatever a caller builds from them (the report, the error it stops on) is the
// same as when each was drawn right after its run.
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

class FigureQueue {
 public:
  using Draw = std::function<std::vector<Figure>()>;
  explicit FigureQueue(unsigned workers);  // at least one worker
  ~FigureQueue();  // waits for the drawings that started; the others are dropped
  FigureQueue(const FigureQueue&) = delete;
  FigureQueue& operator=(const FigureQueue&) = delete;

  std::size_t submit(Draw draw);                 // its ticket: 0, 1, 2, ... in submission order
  bool ready(std::size_t ticket) const;          // drawn or failed: take() returns at once
  bool failed() const { return failed_; }        // some drawing threw
  std::vector<Figure> take(std::size_t ticket);  // waits; rethrows the drawing's error

 private:
  void work(std::stop_token stop);
  std::mutex mutex_;
  std::condition_variable_any wake_;
  std::deque<std::packaged_task<std::vector<Figure>()>> pending_;
  std::vector<std::future<std::vector<Figure>>> results_;  // by ticket
  std::atomic<bool> failed_{false};
  std::vector<std::jthread> workers_;  // last: stopped and joined first
};

// Drawings at once for `requested` (0: one per core of the machine).
unsigned figure_workers(int requested);

}  // namespace armctl::app
