#include "armctl/app/figure_queue.hpp"

#include <algorithm>
#include <chrono>

namespace armctl::app {

FigureQueue::FigureQueue(unsigned workers) {
  for (unsigned k = 0; k < std::max(1u, workers); ++k)
    workers_.emplace_back([this](std::stop_token stop) { work(stop); });
}

FigureQueue::~FigureQueue() {
  {
    const std::lock_guard lock(mutex_);
    pending_.clear();  // not started: dropped (their futures report a broken promise, unread)
  }
  for (auto& w : workers_) w.request_stop();
  wake_.notify_all();
  workers_.clear();  // joins
}

std::size_t FigureQueue::submit(Draw draw) {
  std::packaged_task<std::vector<Figure>()> task([this, draw = std::move(draw)] {
    try {
      return draw();
    } catch (...) {
      failed_ = true;
      throw;
    }
  });
  const std::lock_guard lock(mutex_);
  results_.push_back(task.get_future());
  pending_.push_back(std::move(task));
  wake_.notify_one();
  return results_.size() - 1;
}

bool FigureQueue::ready(std::size_t ticket) const {
  return results_.at(ticket).wait_for(std::chrono::seconds(0)) == std::future_status::ready;
}

std::vector<Figure> FigureQueue::take(std::size_t ticket) { return results_.at(ticket).get(); }

void FigureQueue::work(std::stop_token stop) {
  for (;;) {
    std::packaged_task<std::vector<Figure>()> task;
    {
      std::unique_lock lock(mutex_);
      if (!wake_.wait(lock, stop, [this] { return !pending_.empty(); })) return;
      task = std::move(pending_.front());
      pending_.pop_front();
    }
    task();  // its result or error goes to its future
  }
}

unsigned figure_workers(int requested) {
  if (requested > 0) return static_cast<unsigned>(requested);
  return std::max(1u, std::thread::hardware_concurrency());
}

}  // namespace armctl::app
