#include "security/key_material.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>

#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>
#include <openssl/x509v3.h>

namespace ehs::security {
namespace {

struct Free {
  void operator()(BIO* p) const { BIO_free_all(p); }
  void operator()(X509* p) const { X509_free(p); }
  void operator()(EVP_PKEY* p) const { EVP_PKEY_free(p); }
  void operator()(PKCS7* p) const { PKCS7_free(p); }
  void operator()(X509_STORE* p) const { X509_STORE_free(p); }
};
template <class T>
using Owned = std::unique_ptr<T, Free>;

// The newest OpenSSL error as text ("" if none), clearing the queue.
std::string openssl_reason() {
  const unsigned long e = ERR_peek_last_error();
  ERR_clear_error();
  if (e == 0) return "";
  char buf[256];
  ERR_error_string_n(e, buf, sizeof buf);
  return buf;
}

Owned<BIO> open_readable(const std::string& path, const char* what) {
  if (::access(path.c_str(), F_OK) != 0) throw MaterialError(path, std::string(what) + " missing");
  if (::access(path.c_str(), R_OK) != 0) {
    throw MaterialError(path, std::string(what) + " not readable: " + std::strerror(errno));
  }
  Owned<BIO> b(BIO_new_file(path.c_str(), "r"));
  if (!b) throw MaterialError(path, std::string(what) + " cannot be opened: " + openssl_reason());
  return b;
}

Owned<X509> load_certificate(const std::string& path, const char* what) {
  Owned<BIO> b = open_readable(path, what);
  Owned<X509> c(PEM_read_bio_X509(b.get(), nullptr, nullptr, nullptr));
  if (!c) throw MaterialError(path, std::string(what) + " is not a PEM certificate");
  return c;
}

std::time_t to_time(const ASN1_TIME* t) {
  std::tm tm{};
  ASN1_TIME_to_tm(t, &tm);
  return timegm(&tm);
}

std::string name_entry(X509_NAME* name, int nid) {
  const int i = X509_NAME_get_index_by_NID(name, nid, -1);
  if (i < 0) return "";
  const ASN1_STRING* s = X509_NAME_ENTRY_get_data(X509_NAME_get_entry(name, i));
  return std::string(reinterpret_cast<const char*>(ASN1_STRING_get0_data(s)),
                     static_cast<std::size_t>(ASN1_STRING_length(s)));
}

CertificateInfo info_of(X509* c) {
  CertificateInfo i;
  X509_NAME* name = X509_get_subject_name(c);
  Owned<BIO> mem(BIO_new(BIO_s_mem()));
  X509_NAME_print_ex(mem.get(), name, 0, XN_FLAG_RFC2253);
  char* data = nullptr;
  const long n = BIO_get_mem_data(mem.get(), &data);
  i.subject.assign(data, static_cast<std::size_t>(n));
  i.common_name = name_entry(name, NID_commonName);
  i.role = name_entry(name, NID_organizationalUnitName);
  i.not_before = to_time(X509_get0_notBefore(c));
  i.not_after = to_time(X509_get0_notAfter(c));
  return i;
}

}  // namespace

std::string iso_time(std::time_t t) {
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  return buf;
}

CertificateInfo read_certificate(const std::string& path) {
  return info_of(load_certificate(path, "certificate").get());
}

void check_identity(const std::string& ca, const std::string& certificate,
                    const std::string& private_key, std::time_t now) {
  Owned<X509> ca_cert = load_certificate(ca, "CA certificate");
  Owned<X509> cert = load_certificate(certificate, "certificate");
  const CertificateInfo info = info_of(cert.get());
  if (now < info.not_before) {
    throw MaterialError(certificate, "certificate not valid yet (valid from " +
                                         iso_time(info.not_before) + "Z)");
  }
  if (now > info.not_after) {
    throw MaterialError(certificate, "certificate expired on " + iso_time(info.not_after) + "Z");
  }
  if (X509_verify(cert.get(), X509_get0_pubkey(ca_cert.get())) != 1) {
    ERR_clear_error();
    throw MaterialError(certificate, "certificate not signed by the rig CA " + ca);
  }
  Owned<BIO> kb = open_readable(private_key, "private key");
  Owned<EVP_PKEY> key(PEM_read_bio_PrivateKey(kb.get(), nullptr, nullptr, nullptr));
  if (!key) throw MaterialError(private_key, "private key is not a PEM key (or needs a passphrase)");
  if (X509_check_private_key(cert.get(), key.get()) != 1) {
    ERR_clear_error();
    throw MaterialError(private_key, "private key does not match the certificate " + certificate);
  }
}

void check_signed_document(const std::string& document, const std::string& ca) {
  Owned<X509> ca_cert = load_certificate(ca, "CA certificate");
  Owned<BIO> in = open_readable(document, "signed document");
  BIO* content = nullptr;
  Owned<PKCS7> p7(SMIME_read_PKCS7(in.get(), &content));
  Owned<BIO> content_owner(content);
  if (!p7) throw MaterialError(document, "not an S/MIME signed document: " + openssl_reason());
  Owned<X509_STORE> store(X509_STORE_new());
  X509_STORE_add_cert(store.get(), ca_cert.get());
  X509_STORE_set_purpose(store.get(), X509_PURPOSE_ANY);
  Owned<BIO> out(BIO_new(BIO_s_mem()));
  if (PKCS7_verify(p7.get(), nullptr, store.get(), content, out.get(), PKCS7_TEXT) != 1) {
    throw MaterialError(document, "signature does not verify against the rig CA " + ca + " (" +
                                      openssl_reason() + ")");
  }
}

CertificateInfo check_material(const IdentityFiles& f, std::time_t now) {
  check_identity(f.ca, f.certificate, f.private_key, now);
  check_signed_document(f.governance, f.ca);
  check_signed_document(f.permissions, f.ca);
  return read_certificate(f.certificate);
}

}  // namespace ehs::security
