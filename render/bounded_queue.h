// A blocking FIFO with a fixed capacity: push() waits while it is full (and tells the caller it
// did), pop() waits while it is empty. close() lets consumers drain what is left; cancel()
// drops everything and wakes every waiter (used when a frame failed).
#pragma once
#include <condition_variable>
#include <deque>
#include <mutex>
#include <optional>

namespace shearlab {

template <class T>
class BoundedQueue {
 public:
  explicit BoundedQueue(size_t capacity) : capacity_(capacity < 1 ? 1 : capacity) {}

  enum class Pushed { Now, AfterWaiting, Refused };
  Pushed push(T item) {
    std::unique_lock<std::mutex> lock(mutex_);
    bool waited = false;
    while (items_.size() >= capacity_ && !closed_) {
      waited = true;
      notFull_.wait(lock);
    }
    if (closed_) return Pushed::Refused;
    items_.push_back(std::move(item));
    notEmpty_.notify_one();
    return waited ? Pushed::AfterWaiting : Pushed::Now;
  }

  // Empty once the queue is closed and drained (or cancelled).
  std::optional<T> pop() {
    std::unique_lock<std::mutex> lock(mutex_);
    notEmpty_.wait(lock, [&] { return !items_.empty() || closed_; });
    if (items_.empty()) return std::nullopt;
    T item = std::move(items_.front());
    items_.pop_front();
    notFull_.notify_one();
    return item;
  }

  void close() {
    std::lock_guard<std::mutex> lock(mutex_);
    closed_ = true;
    notEmpty_.notify_all();
    notFull_.notify_all();
  }

  void cancel() {
    std::lock_guard<std::mutex> lock(mutex_);
    closed_ = true;
    items_.clear();
    notEmpty_.notify_all();
    notFull_.notify_all();
  }

 private:
  const size_t capacity_;
  std::mutex mutex_;
  std::condition_variable notEmpty_, notFull_;
  std::deque<T> items_;
  bool closed_ = false;
};

}  // namespace shearlab
