#include "tracking/lane_pool.h"

#include <algorithm>

namespace dvm::tracking {

LanePool::LanePool(int threads) : threads_(std::max(1, threads)) {
  for (int t = 1; t < threads_; ++t) helpers_.emplace_back(&LanePool::Serve, this, t);
}

LanePool::~LanePool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  started_.notify_all();
  for (std::thread& helper : helpers_) helper.join();
}

void LanePool::RunShare(int thread) {
  for (int k = thread; k < count_; k += threads_) {
    try {
      (*lane_)(k);
    } catch (...) {
      errors_[static_cast<size_t>(k)] = std::current_exception();
    }
  }
}

void LanePool::Serve(int thread) {
  long seen_round = 0;
  while (true) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      started_.wait(lock, [&] { return stopping_ || round_ != seen_round; });
      if (stopping_) return;
      seen_round = round_;
    }
    RunShare(thread);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      --running_;
    }
    finished_.notify_one();
  }
}

void LanePool::Run(int count, const std::function<void(int)>& lane) {
  errors_.assign(static_cast<size_t>(std::max(0, count)), nullptr);
  if (helpers_.empty() || count <= 1) {
    for (int k = 0; k < count; ++k) lane(k);
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    lane_ = &lane;
    count_ = count;
    running_ = static_cast<int>(helpers_.size());
    ++round_;
  }
  started_.notify_all();
  RunShare(0);
  {
    std::unique_lock<std::mutex> lock(mutex_);
    finished_.wait(lock, [&] { return running_ == 0; });
  }
  for (const std::exception_ptr& error : errors_) {
    if (error) std::rethrow_exception(error);
  }
}

}  // namespace dvm::tracking
