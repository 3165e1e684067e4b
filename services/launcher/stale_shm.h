#pragma once
// Fast DDS's shared-memory files in /dev/shm left by processes that died
// without closing them (kill -9, a crash), removed before a rig starts.
// A file that any live process may still use is never touched.
//
//   fastrtps_<16 chars>, fastrtps_port<N> (shared-memory transport): each
//     has a lock file (<name>_el) its owner holds with flock() while alive;
//     a lock we can take has no live owner. The rule of `fastdds shm clean`
//     (/usr/share/fastdds/shm/clean.py), which knows only these files.
//   fast_datasharing_<GUID prefix>_<entity id> (data-sharing pools of
//     writers): no lock file. Bytes 4-5 of a Fast DDS 2.9 GUID prefix are the
//     low 16 bits of the owner's pid (little endian). A pool is stale when no
//     live process has a pid with those low bits and no process maps the
//     file (/proc/*/maps): a writer maps its pool for its whole life, and so
//     does every reader matched with it.
//
// The data-sharing abort seen once (ReaderPool::init_shared_segment:
// Assertion 'next_payload_ == end()') is not caused by stale pools: their
// names carry the owner's pid and two random bytes, so a new writer does not
// reopen a dead one's. The installed libfastrtps 2.9.1 asserts against the
// writer's live end() after skipping the history of a writer it matched,
// so a volatile reader that matches a writer while it publishes can see the
// end move between the two; later Fast DDS compares with the end it read
// (docs/distributed-rig.md, known limits).

#include <string>
#include <vector>

namespace ehs::services {

struct StaleShmReport {
  std::vector<std::string> removed;  // file names, without the directory
  int in_use = 0;                    // Fast DDS files left because a live process has them
};

// Removes the stale Fast DDS files in `dir` (normally /dev/shm).
StaleShmReport clean_stale_fastdds_shm(const std::string& dir = "/dev/shm");

// The owner's pid bits of a data-sharing pool file name, or -1 if the name
// is not one: "fast_datasharing_01.0f.7f.01.72.73.4f.25.00.00.00.00_0.0.3.3"
// gives 0x7372.
long datasharing_owner_pid_bits(const std::string& file_name);

}  // namespace ehs::services
