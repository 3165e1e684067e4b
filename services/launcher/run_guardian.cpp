#include "services/launcher/run_guardian.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>

namespace ehs::services {
namespace {

constexpr std::chrono::milliseconds kGroupPoll{20};
constexpr char kWatch = '+';
constexpr char kRelease = '-';

// True while a live (not zombie) process other than this one is in `group`.
bool group_has_others(pid_t group) {
  DIR* proc = opendir("/proc");
  if (proc == nullptr) return false;
  bool found = false;
  const pid_t self = getpid();
  while (dirent* e = readdir(proc)) {
    char* end = nullptr;
    const long pid = std::strtol(e->d_name, &end, 10);
    if (end == e->d_name || *end != '\0' || pid == self) continue;
    std::ifstream in(std::string("/proc/") + e->d_name + "/stat");
    std::string stat;
    std::getline(in, stat);
    // pid (comm) state ppid pgrp ...: comm may hold spaces and parentheses.
    const auto close = stat.rfind(')');
    if (close == std::string::npos) continue;
    char state = 0;
    long ppid = 0, pgrp = 0;
    if (std::sscanf(stat.c_str() + close + 1, " %c %ld %ld", &state, &ppid, &pgrp) != 3) continue;
    if (pgrp == group && state != 'Z' && state != 'X') {
      found = true;
      break;
    }
  }
  closedir(proc);
  return found;
}

[[noreturn]] void guard(int read_fd, std::chrono::milliseconds grace) {
  for (int sig : {SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGPIPE}) std::signal(sig, SIG_IGN);
  std::set<std::string> dirs;
  std::string pending;
  char buf[PIPE_BUF];
  for (;;) {
    const ssize_t n = ::read(read_fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;  // ehs-rig is gone (or closed it)
    pending.append(buf, static_cast<std::size_t>(n));
    std::size_t nl;
    while ((nl = pending.find('\n')) != std::string::npos) {
      const std::string line = pending.substr(0, nl);
      pending.erase(0, nl + 1);
      if (line.size() < 2) continue;
      if (line[0] == kWatch) dirs.insert(line.substr(1));
      if (line[0] == kRelease) dirs.erase(line.substr(1));
    }
  }
  const pid_t group = getpid();
  if (group_has_others(group)) {
    ::kill(-group, SIGTERM);
    const auto deadline = std::chrono::steady_clock::now() + grace;
    while (group_has_others(group) && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(kGroupPoll);
    }
  }
  for (const std::string& d : dirs) {
    std::error_code ignored;
    std::filesystem::remove_all(d, ignored);
  }
  if (group_has_others(group)) {
    ::kill(-group, SIGKILL);  // this process too: the last act
  }
  _exit(0);
}

}  // namespace

RunGuardian::RunGuardian(std::chrono::milliseconds grace) {
  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0) {
    throw std::runtime_error(std::string("run guardian: pipe: ") + std::strerror(errno));
  }
  std::fflush(nullptr);  // nothing buffered is written twice
  pid_ = fork();
  if (pid_ < 0) {
    const int err = errno;
    ::close(fds[0]);
    ::close(fds[1]);
    throw std::runtime_error(std::string("run guardian: fork: ") + std::strerror(err));
  }
  if (pid_ == 0) {
    ::close(fds[1]);
    setpgid(0, 0);
    // Not the launcher's output: a reader of it (| head) waits for no guardian.
    const int null = ::open("/dev/null", O_RDWR);
    if (null >= 0) {
      dup2(null, STDIN_FILENO);
      dup2(null, STDOUT_FILENO);
    }
    guard(fds[0], grace);
  }
  ::close(fds[0]);
  write_fd_ = fds[1];
  setpgid(pid_, pid_);  // before the first child joins it
}

RunGuardian::~RunGuardian() {
  ::close(write_fd_);
  int status = 0;
  while (waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
  }
}

void RunGuardian::send(char op, const std::string& dir) {
  const std::string line = op + dir + "\n";
  if (line.size() > PIPE_BUF) throw std::runtime_error("run guardian: path too long: " + dir);
  ssize_t n;
  do {
    n = ::write(write_fd_, line.data(), line.size());
  } while (n < 0 && errno == EINTR);
}

void RunGuardian::watch_dir(const std::string& dir) { send(kWatch, dir); }
void RunGuardian::release_dir(const std::string& dir) { send(kRelease, dir); }

}  // namespace ehs::services
