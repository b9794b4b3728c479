// PKI: the few OpenSSL operations DDS Security needs, over PEM text: an EC P-256 key, an X.509 certificate
// issued by a CA, and S/MIME signing and checking of a document (the governance and permissions files).
// Errors are Status values carrying OpenSSL's reason. Thread-safe (OpenSSL 3 keeps its error queue per thread).
// Keys and serial numbers come from OpenSSL's CSPRNG, not from a run's seed: they are secrets, not experiment.
#pragma once

#include <cstdint>
#include <string>

#include "common/util/status.h"

namespace lcerl::dds::pki {

// A new EC P-256 private key (the curve Fast DDS's PKI-DH plugin supports with ECDSA-SHA256), PKCS#8 PEM.
StatusOr<std::string> NewPrivateKey();

struct CertificateFields {
  std::string organization;   // O=
  std::string common_name;    // CN=
  int64_t not_before_unix = 0;
  int64_t not_after_unix = 0;
  bool certificate_authority = false;  // basicConstraints CA:TRUE
};

// A certificate for key_pem's public key, signed with issuer_key_pem as issuer_certificate_pem; both empty:
// self-signed with key_pem (a CA's own certificate).
StatusOr<std::string> IssueCertificate(const CertificateFields& fields, const std::string& key_pem,
                                       const std::string& issuer_certificate_pem = "",
                                       const std::string& issuer_key_pem = "");

// The subject as DDS permissions name it: RFC 2253, most specific first ("CN=learner,O=lcerl").
StatusOr<std::string> SubjectName(const std::string& certificate_pem);

struct Validity {
  int64_t not_before_unix = 0;
  int64_t not_after_unix = 0;
};
StatusOr<Validity> ValidityOf(const std::string& certificate_pem);

// OK when certificate_pem's signature verifies with ca_pem's key and its issuer is ca_pem's subject.
Status CheckIssuedBy(const std::string& certificate_pem, const std::string& ca_pem);
// OK when key_pem is the private key of certificate_pem.
Status CheckKeyMatches(const std::string& certificate_pem, const std::string& key_pem);

// document signed as `openssl smime -sign -text` does: clear-signed S/MIME, the document readable inside.
StatusOr<std::string> SignDocument(const std::string& document, const std::string& signer_certificate_pem,
                                   const std::string& signer_key_pem);
// The document inside signed, when it was signed with signer_certificate_pem's own key; Corruption when not
// (edited after signing, or signed with another key -- a certificate that merely chains to the same CA is not
// enough: the certificates the document carries are not trusted).
StatusOr<std::string> VerifySignedDocument(const std::string& signed_smime, const std::string& signer_certificate_pem);

// "2026-12-20T17:00:00" (UTC), the form DDS permissions use for their validity.
std::string UtcTimestamp(int64_t unix_seconds);

}  // namespace lcerl::dds::pki
