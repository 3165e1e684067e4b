// ehs-security-docs: writes a keystore's governance and permissions documents
// (unsigned XML) from the role table and the identities issued so far. Run by
// `ehs-pki permissions`, which then signs them with the rig CA; not edited by
// hand (docs/security.md).
//
//   ehs-security-docs --keystore DIR [--roles FILE]
//     DIR/governance/{none,sign,encrypt}.xml, DIR/permissions.xml

#include <sys/stat.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "security/key_material.h"
#include "security/role_table.h"
#include "security/security_documents.h"

namespace {

void write_file(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  if (!out) throw std::runtime_error(path + ": cannot write");
}

}  // namespace

int main(int argc, char** argv) {
  namespace sec = ehs::security;
  std::string keystore;
  std::string roles = sec::kDefaultRoleTable;
  CLI::App app{"ehs-security-docs: governance and permissions XML from the role table"};
  app.add_option("--keystore", keystore, "Keystore directory (ehs-pki init)")->required();
  app.add_option("--roles", roles, "Role table (a path, or a name in configs/)")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  try {
    const sec::RoleTable table = sec::load_role_table(roles);
    std::vector<sec::CertificateInfo> ids;
    const std::filesystem::path dir = std::filesystem::path(keystore) / "identities";
    if (std::filesystem::is_directory(dir)) {
      std::vector<std::filesystem::path> names;
      for (const auto& e : std::filesystem::directory_iterator(dir)) names.push_back(e.path());
      std::sort(names.begin(), names.end());
      for (const auto& p : names) {
        const std::string cert = (p / "cert.pem").string();
        if (std::filesystem::exists(cert)) ids.push_back(sec::read_certificate(cert));
      }
    }
    std::filesystem::create_directories(std::filesystem::path(keystore) / "governance");
    for (const auto p : {ehs::config::RigSecurity::NONE, ehs::config::RigSecurity::SIGN,
                         ehs::config::RigSecurity::ENCRYPT}) {
      write_file(keystore + "/governance/" + sec::protection_name(p) + ".xml",
                 sec::governance_xml(table, p));
    }
    write_file(keystore + "/permissions.xml", sec::permissions_xml(table, ids));
    std::printf("ehs-security-docs: %zu identities, %zu topics\n", ids.size(), table.topics().size());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ehs-security-docs: %s\n", e.what());
    return 2;
  }
}
