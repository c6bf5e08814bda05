// SPDX-License-Identifier: Apache-2.0
// The DDS Security profile of the ACS bus (docs/security.md), checked before any
// DDS entity exists. Init-time only: OpenSSL allocates; nothing here runs in a control loop.
//
// A PKI folder (config/security/make-pki.sh DIR) holds
//   DIR/identity_ca.pem  DIR/permissions_ca.pem  DIR/governance.p7s
//   DIR/<identity>/cert.pem  DIR/<identity>/key.pem  DIR/<identity>/permissions.p7s
// with the identities controller (acs_task), actuator (acs_sim's plant participant) and
// operator (the only sender of ModeCommands). A participant needs only its own key; of a
// peer it pins, only the certificate.
#pragma once

#include <cstddef>
#include <cstdint>

namespace acs::task {

enum class SecurityStatus : std::uint8_t {
  kOk = 0,
  kNoSupport,             // built without OpenSSL
  kBadPath,               // a path too long for the fixed buffers
  kMissingFile,           // cannot open (errno in the message)
  kBadCertificate,        // not a PEM X.509 certificate
  kCertificateNotYetValid,
  kCertificateExpired,
  kUntrustedCertificate,  // not issued by the configured CA
  kBadKey,                // not a PEM private key (or encrypted)
  kKeyMismatch,           // the key is not the certificate's
  kBadSignedDocument,     // not an S/MIME signed document
  kUntrustedDocument,     // not signed by the permissions CA
  kSubjectMismatch,       // permissions grant another subject than the certificate's
  kDocumentNotYetValid,   // permissions validity
  kDocumentExpired,
};

const char* to_string(SecurityStatus s) noexcept;

// Fixed-size paths of one participant's security files and, optionally, the writer pin of
// its command input (plant role: TorqueCommand; controller role: ModeCommand).
struct SecurityProfile {
  static constexpr std::size_t kPathCapacity = 512;
  bool enabled = false;
  char identity_ca[kPathCapacity] = {};
  char identity_cert[kPathCapacity] = {};
  char private_key[kPathCapacity] = {};
  char permissions_ca[kPathCapacity] = {};
  char governance[kPathCapacity] = {};
  char permissions[kPathCapacity] = {};
  // The participant GUID prefix bytes 0..5 that the accepted writer's participant must carry
  // (derived from the pinned peer's certificate subject), and who that is, for messages.
  bool pin_enabled = false;
  std::uint8_t pin_prefix[6] = {};
  char pin_label[64] = {};
  // Controller role: the SensorSample input pinned the same way (to the actuator's participant).
  bool sample_pin_enabled = false;
  std::uint8_t sample_pin_prefix[6] = {};
  char sample_pin_label[64] = {};
  // Bytes 0..5 of this participant's own GUID prefix, derived from its certificate: after
  // creating the participant DdsIo checks that Cyclone really runs with this identity.
  std::uint8_t own_prefix[6] = {};
};

// Fills the six paths of `identity` in the PKI folder `dir` (not checked here).
SecurityStatus make_security_profile(const char* dir, const char* identity, SecurityProfile& out,
                                     char* err, std::size_t err_size) noexcept;

// Checks every file of the profile before DDS sees it: present and readable; certificate
// PEM, within its validity and issued by the identity CA; private key PEM, unencrypted and the
// certificate's; governance and permissions S/MIME-signed by the permissions CA; permissions
// for this certificate's subject and within their validity. Fills own_prefix. On failure err
// says what, where and which value: "DIR/controller/cert.pem: certificate expired on ...".
SecurityStatus check_security_profile(SecurityProfile& p, char* err, std::size_t err_size) noexcept;

// Pins the profile's command input to the participant of `cert_path` (present, a PEM
// certificate within its validity, issued by the profile's identity CA).
SecurityStatus pin_writer_certificate(SecurityProfile& p, const char* cert_path, const char* label,
                                      char* err, std::size_t err_size) noexcept;
// The same for the controller's SensorSample input.
SecurityStatus pin_sample_writer_certificate(SecurityProfile& p, const char* cert_path,
                                             const char* label, char* err,
                                             std::size_t err_size) noexcept;

// Bytes 0..5 of the participant GUID prefix that DDS Security 1.1 §9.3.3 derives from a
// certificate: bit 47 set, then the first 47 bits of SHA-256 of the DER subject name.
SecurityStatus derive_guid_prefix(const char* cert_path, std::uint8_t out[6], char* err,
                                  std::size_t err_size) noexcept;

// "e5b626c30acf" (13 bytes with the terminator).
void format_prefix(const std::uint8_t prefix[6], char out[13]) noexcept;

}  // namespace acs::task
