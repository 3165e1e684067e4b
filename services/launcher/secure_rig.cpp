#include "services/launcher/secure_rig.h"

#include <sys/wait.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "services/launcher/child_process.h"
#include "services/pubsub/security_settings.h"
#include "services/topics/topic_names.h"

namespace ehs::services {
namespace {

void run_pki(const std::string& bin_dir, const std::string& dir, std::vector<std::string> args) {
  std::vector<std::string> argv = {bin_dir + "/ehs-pki", "--keystore", dir};
  argv.insert(argv.end(), args.begin(), args.end());
  const std::string log = dir + "/ehs-pki.log";
  ChildProcess p("ehs-pki", argv, log);
  while (!p.poll()) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  if (!p.exited_ok()) {
    std::ifstream in(log);
    std::ostringstream text;
    text << in.rdbuf();
    throw std::runtime_error("ehs-pki " + args.front() + " " + p.describe() + ": " + text.str());
  }
}

}  // namespace

void make_throwaway_keystore(const std::string& bin_dir, const std::string& dir) {
  std::filesystem::create_directories(dir);
  run_pki(bin_dir, dir, {"init"});
  for (const LauncherIdentity& id : kLauncherIdentities) {
    run_pki(bin_dir, dir, {"issue", id.role, id.name});
  }
}

void prepare_secure_rig(config::RigConfig& rig, const std::string& bin_dir,
                        const std::string& throwaway_dir) {
  if (!rig.security().enabled()) return;
  config::RigSecurity& s = *rig.mutable_security();
  if (s.keystore().empty()) {
    make_throwaway_keystore(bin_dir, throwaway_dir);
    s.set_keystore(throwaway_dir);
  }
  s.set_keystore(std::filesystem::absolute(s.keystore()).lexically_normal().string());
  check_security_material(rig, topics::kServiceLauncher);
}

}  // namespace ehs::services
