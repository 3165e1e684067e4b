#pragma once
// Moves trace output off the loop thread. The loop pushes a row (a copy into
// a ring, no lock, no system call); a writer thread at normal scheduling
// drains the ring every drain period and hands each row to the sink, which
// formats and writes it. Formatting a trace row (20-28 numbers at 17
// digits) and the write(2) of its buffer took microseconds to milliseconds
// inside the 1 kHz period, before the next sample went out.
//
// One producer at a time: pushes must not run concurrently (the nodes push
// under their own lock). A full ring drops the row and counts it; finish()
// then throws, so an incomplete trace is reported, never passed off as whole.

#include <pthread.h>
#include <sched.h>

#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace ehs::services {

template <class Row>
class BackgroundRowWriter {
 public:
  using Sink = std::function<void(const Row&)>;

  // capacity: rows the ring holds (the writer may fall behind by this many);
  // drain_period: how long the writer sleeps between drains.
  BackgroundRowWriter(std::size_t capacity, std::chrono::milliseconds drain_period, Sink sink)
      : slots_(capacity), drain_period_(drain_period), sink_(std::move(sink)) {
    if (capacity == 0) throw std::invalid_argument("BackgroundRowWriter: capacity must be > 0");
    writer_ = std::thread([this] { run(); });
  }
  ~BackgroundRowWriter() { stop_writer(); }
  BackgroundRowWriter(const BackgroundRowWriter&) = delete;
  BackgroundRowWriter& operator=(const BackgroundRowWriter&) = delete;

  // Loop thread. false: the ring was full and the row is dropped (counted).
  bool push(const Row& row) {
    const std::size_t head = head_.load(std::memory_order_relaxed);
    if (head - tail_.load(std::memory_order_acquire) == slots_.size()) {
      dropped_.fetch_add(1, std::memory_order_relaxed);
      return false;
    }
    slots_[head % slots_.size()] = row;
    head_.store(head + 1, std::memory_order_release);
    return true;
  }

  // Stops the writer after it has handed every pushed row to the sink.
  // Throws std::runtime_error if rows were dropped: what says how many.
  void finish() {
    stop_writer();
    const std::uint64_t lost = dropped_.load();
    if (lost > 0) {
      throw std::runtime_error(std::to_string(lost) + " trace rows dropped: the writer thread fell " +
                               "more than " + std::to_string(slots_.size()) + " rows behind");
    }
  }

  std::uint64_t dropped() const { return dropped_.load(); }
  std::size_t written() const { return written_.load(); }

 private:
  void run() {
    // The thread inherits the loop's SCHED_FIFO (services/app/realtime_priority.h):
    // formatting must never compete with the loop, so it runs at normal priority.
    sched_param normal{};
    normal.sched_priority = 0;
    pthread_setschedparam(pthread_self(), SCHED_OTHER, &normal);
    for (;;) {
      const bool last = stopping_.load(std::memory_order_acquire);
      drain();
      if (last) return;  // stopping was seen before this drain: nothing is left
      std::this_thread::sleep_for(drain_period_);
    }
  }

  void drain() {
    std::size_t tail = tail_.load(std::memory_order_relaxed);
    const std::size_t head = head_.load(std::memory_order_acquire);
    for (; tail != head; ++tail) {
      sink_(slots_[tail % slots_.size()]);
      tail_.store(tail + 1, std::memory_order_release);
    }
    written_.store(tail, std::memory_order_relaxed);
  }

  void stop_writer() {
    stopping_.store(true, std::memory_order_release);
    if (writer_.joinable()) writer_.join();
  }

  std::vector<Row> slots_;
  std::chrono::milliseconds drain_period_;
  Sink sink_;
  std::atomic<std::size_t> head_{0};  // next slot the loop writes
  std::atomic<std::size_t> tail_{0};  // next slot the writer reads
  std::atomic<std::uint64_t> dropped_{0};
  std::atomic<std::size_t> written_{0};
  std::atomic<bool> stopping_{false};
  std::thread writer_;
};

}  // namespace ehs::services
