#pragma once
// The DDS domains of `ehs-rig table1`'s rigs side by side: `count`
// consecutive domains from `base` (wrapping past `max_id` to 0), each held by
// one running rig at a time. A rig that takes a domain in turn instead (case
// k on base + k % count) can land on the domain of a rig still running when
// the cases do not end in the order they started: the two rigs then hear
// each other (measured: a supervisor that "joined a running loop" and a
// plant that never got its first command).

#include <condition_variable>
#include <mutex>
#include <vector>

namespace ehs::services {

class DomainPool {
 public:
  DomainPool(unsigned base, unsigned count, unsigned max_id) {
    for (unsigned i = 0; i < count; ++i) free_.push_back((base + i) % (max_id + 1));
  }

  // A domain no other lease of this pool holds, until the lease ends.
  class Lease {
   public:
    Lease(DomainPool& pool, unsigned domain) : pool_(pool), domain_(domain) {}
    ~Lease() { pool_.give_back(domain_); }
    Lease(const Lease&) = delete;
    Lease& operator=(const Lease&) = delete;
    unsigned domain() const { return domain_; }

   private:
    DomainPool& pool_;
    unsigned domain_;
  };

  // Waits while every domain is held (more callers than domains).
  unsigned take() {
    std::unique_lock<std::mutex> lock(mu_);
    freed_.wait(lock, [this] { return !free_.empty(); });
    const unsigned d = free_.front();
    free_.erase(free_.begin());
    return d;
  }

 private:
  void give_back(unsigned domain) {
    {
      std::lock_guard<std::mutex> lock(mu_);
      free_.push_back(domain);
    }
    freed_.notify_one();
  }

  std::mutex mu_;
  std::condition_variable freed_;
  std::vector<unsigned> free_;
};

}  // namespace ehs::services
