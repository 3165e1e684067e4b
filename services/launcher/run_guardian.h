#pragma once
// The guardian of one ehs-rig process: whatever ends ehs-rig
// (SIGKILL, SIGPIPE, an exception), its children and its temporary run
// folders do not outlive it.
//
// A small helper process, forked before ehs-rig starts any thread, leads a
// process group of its own that every child of the rig joins
// (RigRunRequest::process_group). It holds the read end of a pipe whose
// write end only ehs-rig has (close-on-exec, so no service inherits it).
// When that end closes (ehs-rig is gone, however), the guardian sends the
// group SIGTERM (the services' clean stop: safe state first), waits up to the
// grace for the group to empty, removes the run folders still registered,
// then SIGKILLs whatever is left. The children's own parent-death signal
// (child_process.h) is the second layer. The guardian ignores the terminal's
// and the pipe's signals so it survives what killed ehs-rig.

#include <sys/types.h>

#include <chrono>
#include <string>

namespace ehs::services {

class RunGuardian {
 public:
  // Forks the guardian. Call before any thread starts (the child is a copy
  // of this process). Throws std::runtime_error if it cannot.
  explicit RunGuardian(std::chrono::milliseconds grace);
  // Closes the pipe and waits for the guardian: with every child stopped and
  // every folder released it ends at once.
  ~RunGuardian();
  RunGuardian(const RunGuardian&) = delete;
  RunGuardian& operator=(const RunGuardian&) = delete;

  // The process group the rig's children join.
  pid_t process_group() const { return pid_; }
  // A folder the guardian removes if ehs-rig dies before release_dir().
  // Safe from several threads (one write(2) of less than PIPE_BUF each).
  void watch_dir(const std::string& dir);
  void release_dir(const std::string& dir);

 private:
  void send(char op, const std::string& dir);
  pid_t pid_ = -1;
  int write_fd_ = -1;
};

}  // namespace ehs::services
