#pragma once
// Internal to dvm_tracking: runs the tracks of an ensemble (TrackVideoOptions::starts) on
// several threads, frame by frame. Each call hands out the lanes 0 … count−1 round robin
// to the threads (the calling one among them) and returns when all are done; an exception
// thrown by a lane is rethrown to the caller (the first, by lane order).
//
//   LanePool pool(2);                                   // the caller and one more thread
//   pool.Run(5, [&](int k) { seen[k] = trackers[k].Track(frame); });

#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace dvm::tracking {

class LanePool {
 public:
  explicit LanePool(int threads);  // 1: every lane on the calling thread, no thread made
  ~LanePool();
  LanePool(const LanePool&) = delete;
  LanePool& operator=(const LanePool&) = delete;

  void Run(int count, const std::function<void(int)>& lane);

 private:
  void RunShare(int thread);
  void Serve(int thread);

  const int threads_;
  std::mutex mutex_;
  std::condition_variable started_, finished_;
  const std::function<void(int)>* lane_ = nullptr;
  int count_ = 0;
  long round_ = 0;
  int running_ = 0;  // helper threads not yet done with this round
  bool stopping_ = false;
  std::vector<std::exception_ptr> errors_;  // per lane, this round
  std::vector<std::thread> helpers_;
};

}  // namespace dvm::tracking
