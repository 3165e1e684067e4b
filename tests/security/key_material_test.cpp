// The checks every process makes of its DDS-Security material before joining
// the domain (security/key_material.h), on keystores made by ehs-pki in the
// test's own temporary directory (a throw-away CA each).
#include <sys/stat.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "security/key_material.h"
#include "security/keystore.h"

namespace ehs::security {
namespace {

std::string temp_dir() {
  std::string p = ::testing::TempDir() + "ehs-pki-test-XXXXXX";
  if (mkdtemp(p.data()) == nullptr) ADD_FAILURE() << "mkdtemp";
  return p;
}

std::string pki(const std::string& keystore, const std::string& args) {
  const std::string out = keystore + ".out";
  const std::string cmd = std::string(EHS_PKI) + " --keystore " + keystore + " " + args + " >" +
                          out + " 2>&1";
  const int rc = std::system(cmd.c_str());
  std::ifstream in(out);
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_EQ(rc, 0) << cmd << "\n" << ss.str();
  return ss.str();
}

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The reason of the MaterialError `f` throws, "" if none.
template <class F>
std::string refusal(F f) {
  try {
    f();
  } catch (const MaterialError& e) {
    return e.what();
  }
  return "";
}

class KeyMaterial : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string(temp_dir());
    ks_ = new std::string(*dir_ + "/ks");
    pki(*ks_, "init");
    pki(*ks_, "issue plant plant");
    pki(*ks_, "issue observer watcher");
    pki(*ks_, "--days -1 issue plant stale");
    other_ = new std::string(*dir_ + "/other");
    pki(*other_, "init");
    pki(*other_, "issue plant plant");
  }
  static void TearDownTestSuite() {
    std::filesystem::remove_all(*dir_);
    delete dir_;
    delete ks_;
    delete other_;
  }
  static IdentityFiles files(const std::string& name) {
    return identity_files(*ks_, name, config::RigSecurity::ENCRYPT);
  }
  static std::string* dir_;
  static std::string* ks_;
  static std::string* other_;
};
std::string* KeyMaterial::dir_ = nullptr;
std::string* KeyMaterial::ks_ = nullptr;
std::string* KeyMaterial::other_ = nullptr;

TEST_F(KeyMaterial, AnIssuedIdentityPassesAndCarriesItsRole) {
  const CertificateInfo c = check_material(files("watcher"), std::time(nullptr));
  EXPECT_EQ(c.subject, "CN=watcher,OU=observer,O=EHS Rig");
  EXPECT_EQ(c.role, "observer");
  EXPECT_EQ(c.common_name, "watcher");
  EXPECT_LT(c.not_before, c.not_after);
}

TEST_F(KeyMaterial, PrivateKeysAre0600AndNeverListed) {
  struct stat st {};
  ASSERT_EQ(stat(files("plant").private_key.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600);
  ASSERT_EQ(stat((*ks_ + "/ca/ca.key").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600);
  const std::string list = pki(*ks_, "list");
  EXPECT_NE(list.find("watcher"), std::string::npos) << list;
  EXPECT_NE(list.find("observer"), std::string::npos) << list;
  EXPECT_EQ(list.find("PRIVATE KEY"), std::string::npos) << list;
  EXPECT_EQ(list.find(read(files("plant").private_key).substr(40, 20)), std::string::npos);
}

TEST_F(KeyMaterial, ExpiredCertificateIsRefusedNamingTheFile) {
  const IdentityFiles f = files("stale");
  const std::string why = refusal([&] { check_material(f, std::time(nullptr)); });
  EXPECT_NE(why.find(f.certificate + ": certificate expired on "), std::string::npos) << why;
}

TEST_F(KeyMaterial, CertificateNotValidYetIsRefused) {
  const IdentityFiles f = files("plant");
  const CertificateInfo c = read_certificate(f.certificate);
  const std::string why = refusal([&] { check_material(f, c.not_before - 3600); });
  EXPECT_NE(why.find(f.certificate + ": certificate not valid yet"), std::string::npos) << why;
  EXPECT_EQ(refusal([&] { check_material(f, c.not_before + 1); }), "");
}

TEST_F(KeyMaterial, KeyOfAnotherIdentityIsRefused) {
  IdentityFiles f = files("plant");
  f.private_key = files("watcher").private_key;
  const std::string why = refusal([&] { check_material(f, std::time(nullptr)); });
  EXPECT_NE(why.find(f.private_key + ": private key does not match the certificate " + f.certificate),
            std::string::npos)
      << why;
}

TEST_F(KeyMaterial, CertificateOfAnotherCaIsRefused) {
  IdentityFiles f = files("plant");
  f.certificate = identity_files(*other_, "plant", config::RigSecurity::ENCRYPT).certificate;
  f.private_key = identity_files(*other_, "plant", config::RigSecurity::ENCRYPT).private_key;
  const std::string why = refusal([&] { check_material(f, std::time(nullptr)); });
  EXPECT_NE(why.find(f.certificate + ": certificate not signed by the rig CA"), std::string::npos) << why;
}

TEST_F(KeyMaterial, MissingAndMalformedFilesAreNamed) {
  IdentityFiles f = files("nobody");
  std::string why = refusal([&] { check_material(f, std::time(nullptr)); });
  EXPECT_NE(why.find(f.certificate + ": certificate missing"), std::string::npos) << why;
  f = files("plant");
  f.private_key = *dir_ + "/garbage.pem";
  std::ofstream(f.private_key) << "not a key\n";
  why = refusal([&] { check_material(f, std::time(nullptr)); });
  EXPECT_NE(why.find(f.private_key + ": private key is not a PEM key"), std::string::npos) << why;
}

TEST_F(KeyMaterial, TamperedPermissionsFailTheirSignature) {
  IdentityFiles f = files("plant");
  std::string doc = read(f.permissions);
  const auto at = doc.find("<default>DENY</default>");
  ASSERT_NE(at, std::string::npos);
  doc.replace(at, 23, "<default>ALLOW</default>");
  f.permissions = *dir_ + "/tampered.p7s";
  std::ofstream(f.permissions) << doc;
  const std::string why = refusal([&] { check_material(f, std::time(nullptr)); });
  EXPECT_NE(why.find(f.permissions + ": signature does not verify against the rig CA"),
            std::string::npos)
      << why;
  // The same document signed by another CA fails too.
  f.permissions = identity_files(*other_, "plant", config::RigSecurity::ENCRYPT).permissions;
  EXPECT_NE(refusal([&] { check_material(f, std::time(nullptr)); }).find("signature does not verify"),
            std::string::npos);
}

TEST_F(KeyMaterial, EveryProtectionLevelHasItsSignedGovernance) {
  for (const auto p : {config::RigSecurity::NONE, config::RigSecurity::SIGN, config::RigSecurity::ENCRYPT}) {
    const IdentityFiles f = identity_files(*ks_, "plant", p);
    EXPECT_EQ(refusal([&] { check_signed_document(f.governance, f.ca); }), "") << f.governance;
    EXPECT_NE(read(f.governance).find(std::string("<data_protection_kind>") +
                                      (p == config::RigSecurity::NONE   ? "NONE"
                                       : p == config::RigSecurity::SIGN ? "SIGN"
                                                                        : "ENCRYPT")),
              std::string::npos);
  }
}

// `ehs-pki --help` is a question, not an error: the synopsis on stdout, exit 0
// (the container image test asks every shipped program); a wrong call is.
TEST(EhsPki, HelpPrintsTheSynopsisOnStdoutAndExitsZero) {
  const std::string out = temp_dir() + "/help.out";
  const int help = std::system((std::string(EHS_PKI) + " --help >" + out + " 2>/dev/null").c_str());
  EXPECT_EQ(help, 0);
  EXPECT_NE(read(out).find("issue ROLE NAME"), std::string::npos) << read(out);
  const int wrong = std::system((std::string(EHS_PKI) + " frobnicate >/dev/null 2>&1").c_str());
  ASSERT_TRUE(WIFEXITED(wrong));
  EXPECT_EQ(WEXITSTATUS(wrong), 2);
}

}  // namespace
}  // namespace ehs::security
