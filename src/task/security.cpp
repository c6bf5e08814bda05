// SPDX-License-Identifier: Apache-2.0
// Init-time checks of the DDS Security files (OpenSSL's libcrypto; it allocates, which is
// allowed here: this runs before the control loop, never in it).
#include "acs/task/security.hpp"

#include <climits>
#include <cstdlib>

#include <cerrno>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <ctime>

#ifdef ACS_HAVE_OPENSSL
#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/sha.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>
#endif

namespace acs::task {

const char* to_string(SecurityStatus s) noexcept {
  switch (s) {
    case SecurityStatus::kOk: return "ok";
    case SecurityStatus::kNoSupport: return "no_support";
    case SecurityStatus::kBadPath: return "bad_path";
    case SecurityStatus::kMissingFile: return "missing_file";
    case SecurityStatus::kBadCertificate: return "bad_certificate";
    case SecurityStatus::kCertificateNotYetValid: return "certificate_not_yet_valid";
    case SecurityStatus::kCertificateExpired: return "certificate_expired";
    case SecurityStatus::kUntrustedCertificate: return "untrusted_certificate";
    case SecurityStatus::kBadKey: return "bad_key";
    case SecurityStatus::kKeyMismatch: return "key_mismatch";
    case SecurityStatus::kBadSignedDocument: return "bad_signed_document";
    case SecurityStatus::kUntrustedDocument: return "untrusted_document";
    case SecurityStatus::kSubjectMismatch: return "subject_mismatch";
    case SecurityStatus::kDocumentNotYetValid: return "document_not_yet_valid";
    case SecurityStatus::kDocumentExpired: return "document_expired";
  }
  return "unknown";
}

void format_prefix(const std::uint8_t prefix[6], char out[13]) noexcept {
  for (int i = 0; i < 6; ++i) {
    std::snprintf(out + 2 * i, 3, "%02x", prefix[i]);
  }
}

namespace {

__attribute__((format(printf, 4, 5))) SecurityStatus fail(SecurityStatus s, char* err,
                                                           std::size_t n, const char* fmt,
                                                           ...) noexcept {
  va_list ap;
  va_start(ap, fmt);
  std::vsnprintf(err, n, fmt, ap);
  va_end(ap);
  return s;
}

bool join(char* out, const char* dir, const char* identity, const char* file) noexcept {
  const int w = identity != nullptr
                    ? std::snprintf(out, SecurityProfile::kPathCapacity, "%s/%s/%s", dir, identity, file)
                    : std::snprintf(out, SecurityProfile::kPathCapacity, "%s/%s", dir, file);
  return w > 0 && static_cast<std::size_t>(w) < SecurityProfile::kPathCapacity;
}

}  // namespace

SecurityStatus make_security_profile(const char* dir_in, const char* identity, SecurityProfile& out,
                                     char* err, std::size_t err_size) noexcept {
  // Absolute paths: Cyclone gets them as file: URIs.
  char dir[PATH_MAX];
  if (realpath(dir_in, dir) == nullptr) {
    return fail(SecurityStatus::kMissingFile, err, err_size, "%s: security folder: %s", dir_in,
                std::strerror(errno));
  }
  SecurityProfile p;
  p.enabled = true;
  const bool ok = join(p.identity_ca, dir, nullptr, "identity_ca.pem") &&
                  join(p.permissions_ca, dir, nullptr, "permissions_ca.pem") &&
                  join(p.governance, dir, nullptr, "governance.p7s") &&
                  join(p.identity_cert, dir, identity, "cert.pem") &&
                  join(p.private_key, dir, identity, "key.pem") &&
                  join(p.permissions, dir, identity, "permissions.p7s");
  if (!ok) {
    return fail(SecurityStatus::kBadPath, err, err_size, "%s: security folder path too long", dir);
  }
  out = p;
  return SecurityStatus::kOk;
}

#ifdef ACS_HAVE_OPENSSL

namespace {

// Owners of the OpenSSL objects of one check (no exceptions: plain RAII).
struct X509Ptr {
  X509* p = nullptr;
  ~X509Ptr() { X509_free(p); }
};
struct BioPtr {
  BIO* p = nullptr;
  ~BioPtr() { BIO_free(p); }
};

SecurityStatus open_file(const char* path, BioPtr& bio, char* err, std::size_t n) noexcept {
  std::FILE* f = std::fopen(path, "rb");
  if (f == nullptr) {
    return fail(SecurityStatus::kMissingFile, err, n, "%s: cannot open: %s", path,
                std::strerror(errno));
  }
  std::fclose(f);
  bio.p = BIO_new_file(path, "rb");
  if (bio.p == nullptr) {
    return fail(SecurityStatus::kMissingFile, err, n, "%s: cannot open", path);
  }
  return SecurityStatus::kOk;
}

void asn1_time_text(const ASN1_TIME* t, char* out, std::size_t n) noexcept {
  BIO* b = BIO_new(BIO_s_mem());
  out[0] = '\0';
  if (b != nullptr && ASN1_TIME_print(b, t) == 1) {
    const int got = BIO_read(b, out, static_cast<int>(n - 1));
    out[got > 0 ? got : 0] = '\0';
  }
  BIO_free(b);
}

SecurityStatus load_cert(const char* path, X509Ptr& cert, char* err, std::size_t n) noexcept {
  BioPtr bio;
  const SecurityStatus s = open_file(path, bio, err, n);
  if (s != SecurityStatus::kOk) {
    return s;
  }
  cert.p = PEM_read_bio_X509(bio.p, nullptr, nullptr, nullptr);
  if (cert.p == nullptr) {
    return fail(SecurityStatus::kBadCertificate, err, n, "%s: not a PEM X.509 certificate", path);
  }
  char when[64];
  if (X509_cmp_current_time(X509_get0_notBefore(cert.p)) >= 0) {
    asn1_time_text(X509_get0_notBefore(cert.p), when, sizeof when);
    return fail(SecurityStatus::kCertificateNotYetValid, err, n,
                "%s: certificate not valid before %s", path, when);
  }
  if (X509_cmp_current_time(X509_get0_notAfter(cert.p)) <= 0) {
    asn1_time_text(X509_get0_notAfter(cert.p), when, sizeof when);
    return fail(SecurityStatus::kCertificateExpired, err, n, "%s: certificate expired on %s",
                path, when);
  }
  return SecurityStatus::kOk;
}

// Verifies `cert` against the single trusted CA certificate in `ca_path`.
SecurityStatus verify_issued_by(X509* cert, const char* cert_path, const char* ca_path,
                                char* err, std::size_t n) noexcept {
  X509Ptr ca;
  const SecurityStatus s = load_cert(ca_path, ca, err, n);
  if (s != SecurityStatus::kOk) {
    return s;
  }
  X509_STORE* store = X509_STORE_new();
  X509_STORE_CTX* ctx = X509_STORE_CTX_new();
  bool ok = store != nullptr && ctx != nullptr && X509_STORE_add_cert(store, ca.p) == 1 &&
            X509_STORE_CTX_init(ctx, store, cert, nullptr) == 1;
  int code = X509_V_OK;
  if (ok) {
    ok = X509_verify_cert(ctx) == 1;
    code = X509_STORE_CTX_get_error(ctx);
  }
  X509_STORE_CTX_free(ctx);
  X509_STORE_free(store);
  if (!ok) {
    char why[320];
    std::snprintf(why, sizeof why, "not issued by the CA in %s (%s)", ca_path,
                  X509_verify_cert_error_string(code));
    return fail(SecurityStatus::kUntrustedCertificate, err, n, "%s: %s", cert_path, why);
  }
  return SecurityStatus::kOk;
}

// Reads an S/MIME signed document, verifies it with the CA in ca_path and returns its text.
SecurityStatus read_signed(const char* path, const char* ca_path, char* text, std::size_t text_size,
                           char* err, std::size_t n) noexcept {
  X509Ptr ca;
  SecurityStatus s = load_cert(ca_path, ca, err, n);
  if (s != SecurityStatus::kOk) {
    return s;
  }
  BioPtr in;
  s = open_file(path, in, err, n);
  if (s != SecurityStatus::kOk) {
    return s;
  }
  BIO* content = nullptr;
  PKCS7* p7 = SMIME_read_PKCS7(in.p, &content);
  if (p7 == nullptr) {
    BIO_free(content);
    return fail(SecurityStatus::kBadSignedDocument, err, n,
                "%s: not an S/MIME signed document (openssl smime -sign -text)", path);
  }
  X509_STORE* store = X509_STORE_new();
  BIO* out = BIO_new(BIO_s_mem());
  ERR_clear_error();
  const bool ok = store != nullptr && out != nullptr && X509_STORE_add_cert(store, ca.p) == 1 &&
                  PKCS7_verify(p7, nullptr, store, content, out, PKCS7_TEXT) == 1;
  char why[256] = "";
  if (!ok) {
    ERR_error_string_n(ERR_get_error(), why, sizeof why);
  }
  int got = 0;
  if (ok) {
    got = BIO_read(out, text, static_cast<int>(text_size - 1));
  }
  text[got > 0 ? got : 0] = '\0';
  BIO_free(out);
  X509_STORE_free(store);
  PKCS7_free(p7);
  BIO_free(content);
  if (!ok) {
    char where[640];
    std::snprintf(where, sizeof where, "%s: not signed by the permissions CA in %s", path, ca_path);
    return fail(SecurityStatus::kUntrustedDocument, err, n, "%s (%s)", where, why);
  }
  return SecurityStatus::kOk;
}

// The text between <tag> and </tag> after `from`, into out; pointer after it or nullptr.
const char* element(const char* from, const char* tag, char* out, std::size_t n) noexcept {
  char open[64];
  char close[64];
  std::snprintf(open, sizeof open, "<%s>", tag);
  std::snprintf(close, sizeof close, "</%s>", tag);
  const char* a = std::strstr(from, open);
  if (a == nullptr) {
    return nullptr;
  }
  a += std::strlen(open);
  const char* b = std::strstr(a, close);
  if (b == nullptr) {
    return nullptr;
  }
  while (a < b && (*a == ' ' || *a == '\n' || *a == '\r' || *a == '\t')) {
    ++a;
  }
  std::size_t len = static_cast<std::size_t>(b - a);
  while (len > 0 && (a[len - 1] == ' ' || a[len - 1] == '\n' || a[len - 1] == '\r' || a[len - 1] == '\t')) {
    --len;
  }
  if (len >= n) {
    len = n - 1;
  }
  std::memcpy(out, a, len);
  out[len] = '\0';
  return b + std::strlen(close);
}

// Same set of "key=value" attributes, in any order (commas, optional spaces).
bool same_subject(const char* a, const char* b) noexcept {
  auto count = [](const char* s) {
    int c = *s != '\0' ? 1 : 0;
    for (; *s != '\0'; ++s) {
      c += *s == ',' ? 1 : 0;
    }
    return c;
  };
  if (count(a) != count(b)) {
    return false;
  }
  const char* p = a;
  while (*p != '\0') {
    while (*p == ' ') {
      ++p;
    }
    const char* e = std::strchr(p, ',');
    const std::size_t len = e != nullptr ? static_cast<std::size_t>(e - p) : std::strlen(p);
    bool found = false;
    const char* q = b;
    while (*q != '\0' && !found) {
      while (*q == ' ') {
        ++q;
      }
      const char* f = std::strchr(q, ',');
      const std::size_t qlen = f != nullptr ? static_cast<std::size_t>(f - q) : std::strlen(q);
      found = qlen == len && std::strncmp(p, q, len) == 0;
      q = f != nullptr ? f + 1 : q + qlen;
    }
    if (!found) {
      return false;
    }
    p = e != nullptr ? e + 1 : p + len;
  }
  return true;
}

// "2026-12-13T05:00:00" (optionally followed by Z or more) → seconds since 1970 UTC.
bool parse_iso(const char* s, std::time_t& out) noexcept {
  std::tm t{};
  if (std::sscanf(s, "%4d-%2d-%2dT%2d:%2d:%2d", &t.tm_year, &t.tm_mon, &t.tm_mday, &t.tm_hour,
                  &t.tm_min, &t.tm_sec) != 6) {
    return false;
  }
  t.tm_year -= 1900;
  t.tm_mon -= 1;
  out = timegm(&t);
  return true;
}

}  // namespace

SecurityStatus derive_guid_prefix(const char* cert_path, std::uint8_t out[6], char* err,
                                  std::size_t err_size) noexcept {
  X509Ptr cert;
  const SecurityStatus s = load_cert(cert_path, cert, err, err_size);
  if (s != SecurityStatus::kOk) {
    return s;
  }
  unsigned char* der = nullptr;
  const int len = i2d_X509_NAME(X509_get_subject_name(cert.p), &der);
  if (len <= 0) {
    return fail(SecurityStatus::kBadCertificate, err, err_size, "%s: cannot encode the subject",
                cert_path);
  }
  unsigned char h[SHA256_DIGEST_LENGTH];
  SHA256(der, static_cast<std::size_t>(len), h);
  OPENSSL_free(der);
  std::uint8_t high = 0x80;
  for (int i = 0; i < 6; ++i) {
    out[i] = static_cast<std::uint8_t>(high | (h[i] >> 1));
    high = static_cast<std::uint8_t>(h[i] << 7);
  }
  return SecurityStatus::kOk;
}

SecurityStatus check_security_profile(SecurityProfile& p, char* err, std::size_t n) noexcept {
  // The identity: certificate valid and issued by the identity CA, the key its own.
  X509Ptr cert;
  SecurityStatus s = load_cert(p.identity_cert, cert, err, n);
  if (s != SecurityStatus::kOk) {
    return s;
  }
  s = verify_issued_by(cert.p, p.identity_cert, p.identity_ca, err, n);
  if (s != SecurityStatus::kOk) {
    return s;
  }
  {
    BioPtr kb;
    s = open_file(p.private_key, kb, err, n);
    if (s != SecurityStatus::kOk) {
      return s;
    }
    EVP_PKEY* key = PEM_read_bio_PrivateKey(kb.p, nullptr, nullptr, const_cast<char*>(""));
    if (key == nullptr) {
      return fail(SecurityStatus::kBadKey, err, n,
                  "%s: not an unencrypted PEM private key", p.private_key);
    }
    const bool match = X509_check_private_key(cert.p, key) == 1;
    EVP_PKEY_free(key);
    if (!match) {
      return fail(SecurityStatus::kKeyMismatch, err, n, "%s: not the private key of %s",
                  p.private_key, p.identity_cert);
    }
  }
  // The documents: signed by the permissions CA; the permissions for this subject, in force.
  static char text[65536];  // init-time scratch (one check at a time)
  s = read_signed(p.governance, p.permissions_ca, text, sizeof text, err, n);
  if (s != SecurityStatus::kOk) {
    return s;
  }
  if (std::strstr(text, "<domain_access_rules>") == nullptr) {
    return fail(SecurityStatus::kBadSignedDocument, err, n,
                "%s: signed, but not a governance document (no <domain_access_rules>)",
                p.governance);
  }
  s = read_signed(p.permissions, p.permissions_ca, text, sizeof text, err, n);
  if (s != SecurityStatus::kOk) {
    return s;
  }
  char subject[512] = "";
  {
    BIO* b = BIO_new(BIO_s_mem());
    if (b != nullptr && X509_NAME_print_ex(b, X509_get_subject_name(cert.p), 0, XN_FLAG_RFC2253) >= 0) {
      const int got = BIO_read(b, subject, static_cast<int>(sizeof subject - 1));
      subject[got > 0 ? got : 0] = '\0';
    }
    BIO_free(b);
  }
  const char* at = text;
  char granted[512];
  bool found = false;
  while ((at = element(at, "subject_name", granted, sizeof granted)) != nullptr) {
    if (same_subject(granted, subject)) {
      found = true;
      break;
    }
  }
  if (!found) {
    char why[700];
    std::snprintf(why, sizeof why, "no grant for the subject \"%s\" of %s", subject, p.identity_cert);
    return fail(SecurityStatus::kSubjectMismatch, err, n, "%s: %s", p.permissions, why);
  }
  char nb[64];
  char na[64];
  std::time_t t_nb = 0;
  std::time_t t_na = 0;
  if (element(at, "not_before", nb, sizeof nb) == nullptr || element(at, "not_after", na, sizeof na) == nullptr ||
      !parse_iso(nb, t_nb) || !parse_iso(na, t_na)) {
    return fail(SecurityStatus::kBadSignedDocument, err, n,
                "%s: the grant has no readable <validity> (not_before, not_after)", p.permissions);
  }
  const std::time_t now = std::time(nullptr);
  if (now < t_nb) {
    return fail(SecurityStatus::kDocumentNotYetValid, err, n, "%s: permissions not valid before %s",
                p.permissions, nb);
  }
  if (now > t_na) {
    return fail(SecurityStatus::kDocumentExpired, err, n, "%s: permissions expired on %s",
                p.permissions, na);
  }
  return derive_guid_prefix(p.identity_cert, p.own_prefix, err, n);
}

namespace {
// A pinned peer's certificate (present, PEM, within its validity, issued by the profile's
// identity CA) → the GUID prefix its participant must carry.
SecurityStatus pinned_prefix(const SecurityProfile& p, const char* cert_path, std::uint8_t out[6],
                             char* err, std::size_t n) noexcept {
  X509Ptr cert;
  SecurityStatus s = load_cert(cert_path, cert, err, n);
  if (s != SecurityStatus::kOk) {
    return s;
  }
  s = verify_issued_by(cert.p, cert_path, p.identity_ca, err, n);
  if (s != SecurityStatus::kOk) {
    return s;
  }
  return derive_guid_prefix(cert_path, out, err, n);
}
}  // namespace

SecurityStatus pin_writer_certificate(SecurityProfile& p, const char* cert_path, const char* label,
                                      char* err, std::size_t n) noexcept {
  const SecurityStatus s = pinned_prefix(p, cert_path, p.pin_prefix, err, n);
  if (s != SecurityStatus::kOk) {
    return s;
  }
  p.pin_enabled = true;
  std::snprintf(p.pin_label, sizeof p.pin_label, "%s", label);
  return SecurityStatus::kOk;
}

SecurityStatus pin_sample_writer_certificate(SecurityProfile& p, const char* cert_path,
                                             const char* label, char* err, std::size_t n) noexcept {
  const SecurityStatus s = pinned_prefix(p, cert_path, p.sample_pin_prefix, err, n);
  if (s != SecurityStatus::kOk) {
    return s;
  }
  p.sample_pin_enabled = true;
  std::snprintf(p.sample_pin_label, sizeof p.sample_pin_label, "%s", label);
  return SecurityStatus::kOk;
}

#else  // no OpenSSL at configure time: the secure profile cannot be used by this build.

namespace {
SecurityStatus no_support(char* err, std::size_t n) noexcept {
  return fail(SecurityStatus::kNoSupport, err, n,
              "DDS Security: this build has no OpenSSL (libssl-dev missing at configure time)");
}
}  // namespace

SecurityStatus derive_guid_prefix(const char*, std::uint8_t*, char* err, std::size_t n) noexcept {
  return no_support(err, n);
}
SecurityStatus check_security_profile(SecurityProfile&, char* err, std::size_t n) noexcept {
  return no_support(err, n);
}
SecurityStatus pin_writer_certificate(SecurityProfile&, const char*, const char*, char* err,
                                      std::size_t n) noexcept {
  return no_support(err, n);
}
SecurityStatus pin_sample_writer_certificate(SecurityProfile&, const char*, const char*, char* err,
                                             std::size_t n) noexcept {
  return no_support(err, n);
}

#endif

}  // namespace acs::task
