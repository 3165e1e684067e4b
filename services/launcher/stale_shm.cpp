#include "services/launcher/stale_shm.h"

#include <dirent.h>
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <set>
#include <string>

namespace ehs::services {
namespace {

constexpr const char* kSegmentPrefix = "fastrtps_";
constexpr const char* kPortPrefix = "fastrtps_port";
constexpr const char* kLockSuffix = "_el";
constexpr const char* kDataSharingPrefix = "fast_datasharing_";
constexpr std::size_t kSegmentIdLength = 16;
constexpr long kPidBitsMask = 0xffff;

bool starts_with(const std::string& s, const std::string& p) { return s.rfind(p, 0) == 0; }
bool ends_with(const std::string& s, const std::string& p) {
  return s.size() >= p.size() && s.compare(s.size() - p.size(), p.size(), p) == 0;
}

std::vector<std::string> list(const std::string& dir) {
  std::vector<std::string> out;
  DIR* d = opendir(dir.c_str());
  if (d == nullptr) return out;
  while (dirent* e = readdir(d)) {
    const std::string n = e->d_name;
    if (n != "." && n != "..") out.push_back(n);
  }
  closedir(d);
  return out;
}

// Processes that can still use a file: not zombies (a killed process stays
// one until its new parent reaps it, and maps nothing any more).
std::vector<long> live_pids() {
  std::vector<long> out;
  for (const std::string& n : list("/proc")) {
    char* end = nullptr;
    const long pid = std::strtol(n.c_str(), &end, 10);
    if (end == n.c_str() || *end != '\0') continue;
    std::ifstream in("/proc/" + n + "/stat");
    std::string stat;
    std::getline(in, stat);
    const auto close = stat.rfind(')');  // pid (comm) state ...: comm may hold ')'
    if (close == std::string::npos || close + 2 >= stat.size()) continue;  // gone meanwhile
    const char state = stat[close + 2];
    if (state != 'Z' && state != 'X') out.push_back(pid);
  }
  return out;
}

// Every file name under `dir` some process maps.
std::set<std::string> mapped_names(const std::string& dir, const std::vector<long>& pids) {
  std::set<std::string> out;
  const std::string prefix = dir + "/";
  for (long pid : pids) {
    std::ifstream maps("/proc/" + std::to_string(pid) + "/maps");
    std::string line;
    while (std::getline(maps, line)) {
      const auto at = line.find(prefix);
      if (at == std::string::npos) continue;
      std::string name = line.substr(at + prefix.size());
      const auto deleted = name.find(" (deleted)");
      if (deleted != std::string::npos) name.erase(deleted);
      out.insert(name);
    }
  }
  return out;
}

// True if the lock file has no live owner. The lock is kept (fd open) in
// *held while the files are removed, so a starting process cannot take
// them over in between; closed by the caller.
bool lock_is_free(const std::string& path, int* held) {
  const int fd = ::open(path.c_str(), O_RDWR | O_CLOEXEC);
  if (fd < 0) return false;
  if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd);
    return false;
  }
  *held = fd;
  return true;
}

bool remove_file(const std::string& dir, const std::string& name, StaleShmReport* r) {
  if (::unlink((dir + "/" + name).c_str()) != 0) return false;
  r->removed.push_back(name);
  return true;
}

}  // namespace

long datasharing_owner_pid_bits(const std::string& file_name) {
  if (!starts_with(file_name, kDataSharingPrefix)) return -1;
  // 12 prefix bytes as "xx." groups: bytes 4 and 5 start at 12 and 15.
  const std::string prefix = file_name.substr(std::char_traits<char>::length(kDataSharingPrefix));
  constexpr std::size_t kByte4 = 4 * 3;
  constexpr std::size_t kByte5 = 5 * 3;
  if (prefix.size() < kByte5 + 2) return -1;
  char* end = nullptr;
  const std::string b4 = prefix.substr(kByte4, 2), b5 = prefix.substr(kByte5, 2);
  const long lo = std::strtol(b4.c_str(), &end, 16);
  if (*end != '\0') return -1;
  const long hi = std::strtol(b5.c_str(), &end, 16);
  if (*end != '\0') return -1;
  return lo | (hi << 8);
}

StaleShmReport clean_stale_fastdds_shm(const std::string& dir) {
  StaleShmReport r;
  const std::vector<std::string> names = list(dir);
  const std::set<std::string> present(names.begin(), names.end());
  // Shared-memory transport: segments and ports, by their lock files.
  for (const std::string& n : names) {
    if (!starts_with(n, kSegmentPrefix) || !ends_with(n, kLockSuffix)) continue;
    const std::string base = n.substr(0, n.size() - std::char_traits<char>::length(kLockSuffix));
    const bool port = starts_with(base, kPortPrefix);
    const bool segment = !port && base.size() == std::char_traits<char>::length(kSegmentPrefix) +
                                                     kSegmentIdLength;
    if (!port && !segment) continue;
    int held = -1;
    if (!lock_is_free(dir + "/" + n, &held)) {
      ++r.in_use;
      continue;
    }
    if (present.count(base)) remove_file(dir, base, &r);
    if (port) {
      const std::string mutex = "sem." + base + "_mutex";
      if (present.count(mutex)) remove_file(dir, mutex, &r);
    }
    remove_file(dir, n, &r);
    ::close(held);
  }
  // Data-sharing pools: by owner pid bits and mappings.
  const std::vector<long> pids = live_pids();
  std::set<long> live_bits;
  for (long p : pids) live_bits.insert(p & kPidBitsMask);
  std::set<std::string> mapped;
  bool mapped_known = false;
  for (const std::string& n : names) {
    const long bits = datasharing_owner_pid_bits(n);
    if (bits < 0) continue;
    if (live_bits.count(bits)) {
      ++r.in_use;
      continue;
    }
    if (!mapped_known) {
      mapped = mapped_names(dir, pids);
      mapped_known = true;
    }
    if (mapped.count(n)) {
      ++r.in_use;
      continue;
    }
    remove_file(dir, n, &r);
  }
  return r;
}

}  // namespace ehs::services
