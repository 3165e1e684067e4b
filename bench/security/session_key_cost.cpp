// session_key_cost: what Fast DDS 2.9.1's builtin AES-GCM-GMAC plugin spends
// in OpenSSL for every protected sample it receives (docs/benchmarks.md,
// "Secure rig against the insecure one").
//
// AESGCMGMAC_Transform::decode_serialized_payload derives the session key
// anew for each received sample (compute_sessionkey: EVP_PKEY_new_mac_key +
// EVP_DigestSign, HMAC-SHA256 of the master key), then decrypts on a new
// EVP_CIPHER_CTX (AES-256-GCM); the sender derives its session key once per
// max_blocks_per_session samples. This program makes the same calls, in the
// same order, on buffers of a loop sample's size, and prints the mean time
// of each: the middleware's crypto cost per hop on this host, apart from
// Fast DDS itself.
//
//   session_key_cost [--calls N]

#include <openssl/evp.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

namespace {

constexpr int kDefaultCalls = 20000;
constexpr std::size_t kKeyBytes = 32;      // AES-256 master key (the plugin's default)
constexpr std::size_t kIvBytes = 12;       // GCM initialisation vector
constexpr std::size_t kTagBytes = 16;      // GCM tag
constexpr std::size_t kSourceBytes = 30;   // "SessionKey" + salt + session id, as the plugin hashes
constexpr std::size_t kPayloadBytes = 196;  // the largest loop sample (ValveRequest CDR)

double mean_us(std::chrono::steady_clock::duration d, int n) {
  return std::chrono::duration<double, std::micro>(d).count() / n;
}

// One session-key derivation as compute_sessionkey does it.
bool session_key(const std::array<unsigned char, kKeyBytes>& master,
                 const std::array<unsigned char, kSourceBytes>& source,
                 std::array<unsigned char, kKeyBytes>& out) {
  EVP_PKEY* key = EVP_PKEY_new_mac_key(EVP_PKEY_HMAC, nullptr, master.data(), kKeyBytes);
  EVP_MD_CTX* ctx = EVP_MD_CTX_new();
  std::size_t len = 0;
  const bool ok = key != nullptr && ctx != nullptr &&
                  EVP_DigestSignInit(ctx, nullptr, EVP_sha256(), nullptr, key) == 1 &&
                  EVP_DigestSignUpdate(ctx, source.data(), source.size()) == 1 &&
                  EVP_DigestSignFinal(ctx, nullptr, &len) == 1 && len == out.size() &&
                  EVP_DigestSignFinal(ctx, out.data(), &len) == 1;
  EVP_PKEY_free(key);
  EVP_MD_CTX_free(ctx);
  return ok;
}

// One AES-256-GCM encryption of a payload on a new context, with its tag.
bool encrypt(const std::array<unsigned char, kKeyBytes>& key,
             const std::array<unsigned char, kIvBytes>& iv,
             const std::array<unsigned char, kPayloadBytes>& plain,
             std::array<unsigned char, kPayloadBytes + kTagBytes>& out) {
  EVP_CIPHER_CTX* ctx = EVP_CIPHER_CTX_new();
  int n = 0, final_n = 0;
  const bool ok =
      ctx != nullptr && EVP_EncryptInit(ctx, EVP_aes_256_gcm(), key.data(), iv.data()) == 1 &&
      EVP_EncryptUpdate(ctx, out.data(), &n, plain.data(), static_cast<int>(plain.size())) == 1 &&
      EVP_EncryptFinal(ctx, out.data() + n, &final_n) == 1 &&
      EVP_CIPHER_CTX_ctrl(ctx, EVP_CTRL_GCM_GET_TAG, static_cast<int>(kTagBytes),
                          out.data() + kPayloadBytes) == 1;
  EVP_CIPHER_CTX_free(ctx);
  return ok;
}

}  // namespace

int main(int argc, char** argv) {
  int calls = kDefaultCalls;
  if (argc == 3 && std::string(argv[1]) == "--calls") calls = std::atoi(argv[2]);
  if (argc != 1 && (argc != 3 || calls <= 0)) {
    std::fprintf(stderr, "usage: session_key_cost [--calls N]   (N > 0)\n");
    return 2;
  }
  std::array<unsigned char, kKeyBytes> master{}, derived{};
  std::array<unsigned char, kSourceBytes> source{};
  std::array<unsigned char, kIvBytes> iv{};
  std::array<unsigned char, kPayloadBytes> plain{};
  std::array<unsigned char, kPayloadBytes + kTagBytes> sealed{};
  master.fill(1);
  plain.fill(2);
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < calls; ++i) {
    if (!session_key(master, source, derived)) return 1;
  }
  const auto t1 = std::chrono::steady_clock::now();
  for (int i = 0; i < calls; ++i) {
    if (!encrypt(derived, iv, plain, sealed)) return 1;
  }
  const auto t2 = std::chrono::steady_clock::now();
  std::printf("session key (HMAC-SHA256 via EVP_PKEY, per received sample): %.1f us\n",
              mean_us(t1 - t0, calls));
  std::printf("AES-256-GCM of %zu bytes on a new context (per sample, each side): %.1f us\n",
              kPayloadBytes, mean_us(t2 - t1, calls));
  return 0;
}
