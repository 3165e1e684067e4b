#pragma once
// ehs-rig's side of DDS-Security (docs/security.md): `--secure` and the rig
// file's security block made ready for the services it starts. Without a
// keystore, a throw-away one (its own CA, one identity per process, gone with
// the run) made by scripts/ehs-pki.

#include <string>

#include "idl/ehs_rig.pb.h"

namespace ehs::services {

// The identities ehs-rig's processes use by default (security/keystore.h),
// with their roles: {"plant", "plant"}, ..., {"launcher", "observer"}.
struct LauncherIdentity {
  const char* name;
  const char* role;
};
inline constexpr LauncherIdentity kLauncherIdentities[] = {
    {"plant", "plant"},         {"filter", "filter"},     {"controller", "controller"},
    {"supervisor", "supervisor"}, {"recorder", "recorder"}, {"launcher", "observer"}};

// Runs `ehs-pki` (in bin_dir) to make a keystore in dir (created) holding a
// new CA and every identity of kLauncherIdentities. Throws std::runtime_error
// with ehs-pki's output when it fails.
void make_throwaway_keystore(const std::string& bin_dir, const std::string& dir);

// Security enabled: the keystore path made absolute (the services' rig file
// lives elsewhere); none given: a throw-away keystore in throwaway_dir. Then
// the launcher's own material is checked (security::MaterialError).
void prepare_secure_rig(config::RigConfig& rig, const std::string& bin_dir,
                        const std::string& throwaway_dir);

}  // namespace ehs::services
