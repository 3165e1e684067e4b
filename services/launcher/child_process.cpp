#include "services/launcher/child_process.h"

#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstring>
#include <stdexcept>
#include <thread>

namespace ehs::services {
namespace {
constexpr std::chrono::milliseconds kReapPoll{5};
// What the child does when its parent is gone before exec.
constexpr int kOrphanExit = 127;

// In the child, between fork and exec: async-signal-safe calls only. Reports
// a failure's errno on `report` (close-on-exec: a successful exec closes it).
[[noreturn]] void exec_child(char* const* args, const char* log_path, pid_t parent,
                             pid_t process_group, int report) {
  auto fail = [report](int err) {
    ssize_t ignored = ::write(report, &err, sizeof err);
    (void)ignored;
    _exit(kOrphanExit);
  };
  if (process_group != ChildProcess::kSameGroup && setpgid(0, process_group) != 0) fail(errno);
  if (prctl(PR_SET_PDEATHSIG, SIGTERM) != 0) fail(errno);
  // The parent may have died before the request: then nobody will signal us.
  if (getppid() != parent) _exit(kOrphanExit);
  // The launcher may ignore SIGPIPE or block signals; a service starts clean.
  struct sigaction dfl{};
  dfl.sa_handler = SIG_DFL;
  sigaction(SIGPIPE, &dfl, nullptr);
  sigset_t none;
  sigemptyset(&none);
  sigprocmask(SIG_SETMASK, &none, nullptr);
  if (log_path != nullptr) {
    const int fd = ::open(log_path, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) fail(errno);
    if (dup2(fd, STDOUT_FILENO) < 0 || dup2(fd, STDERR_FILENO) < 0) fail(errno);
  }
  execvp(args[0], args);
  fail(errno);
  _exit(kOrphanExit);  // not reached
}
}  // namespace

ChildProcess::ChildProcess(std::string name, const std::vector<std::string>& argv,
                           const std::string& log_path, pid_t process_group)
    : name_(std::move(name)) {
  if (argv.empty()) throw std::runtime_error("cannot start " + name_ + ": empty command line");
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  int report[2];
  if (pipe2(report, O_CLOEXEC) != 0) {
    throw std::runtime_error("cannot start " + argv.front() + ": pipe: " + std::strerror(errno));
  }
  const pid_t parent = getpid();
  pid_ = fork();
  if (pid_ < 0) {
    const int err = errno;
    ::close(report[0]);
    ::close(report[1]);
    throw std::runtime_error("cannot start " + argv.front() + ": fork: " + std::strerror(err));
  }
  if (pid_ == 0) {
    ::close(report[0]);
    exec_child(args.data(), log_path.empty() ? nullptr : log_path.c_str(), parent, process_group,
               report[1]);
  }
  ::close(report[1]);
  // Also from this side, so a signal to the group reaches the child even
  // before it ran (EACCES once it has exec'd: it did it itself).
  if (process_group != kSameGroup) setpgid(pid_, process_group);
  int err = 0;
  ssize_t n;
  do {
    n = ::read(report[0], &err, sizeof err);
  } while (n < 0 && errno == EINTR);
  ::close(report[0]);
  if (n == static_cast<ssize_t>(sizeof err)) {
    waitpid(pid_, &status_, 0);
    ended_ = true;
    throw std::runtime_error("cannot start " + argv.front() + ": " + std::strerror(err));
  }
}

ChildProcess::~ChildProcess() {
  if (!poll()) {
    ::kill(pid_, SIGKILL);
    waitpid(pid_, &status_, 0);
  }
}

bool ChildProcess::poll() {
  if (ended_) return true;
  const pid_t r = waitpid(pid_, &status_, WNOHANG);
  if (r == pid_) ended_ = true;
  return ended_;
}

bool ChildProcess::exited_ok() const {
  return ended_ && WIFEXITED(status_) && WEXITSTATUS(status_) == 0;
}

std::string ChildProcess::describe() const {
  if (!ended_) return "running";
  if (WIFEXITED(status_)) return "exited with status " + std::to_string(WEXITSTATUS(status_));
  if (WIFSIGNALED(status_)) {
    const int sig = WTERMSIG(status_);
    return "killed by signal " + std::to_string(sig) + " (" + strsignal(sig) + ")";
  }
  return "ended (wait status " + std::to_string(status_) + ")";
}

void ChildProcess::signal(int sig) const {
  if (!ended_) ::kill(pid_, sig);
}

bool ChildProcess::stop(std::chrono::milliseconds grace) {
  if (poll()) return true;
  ::kill(pid_, SIGTERM);
  const auto deadline = std::chrono::steady_clock::now() + grace;
  while (std::chrono::steady_clock::now() < deadline) {
    if (poll()) return true;
    std::this_thread::sleep_for(kReapPoll);
  }
  ::kill(pid_, SIGKILL);
  waitpid(pid_, &status_, 0);
  ended_ = true;
  return false;
}

}  // namespace ehs::services
