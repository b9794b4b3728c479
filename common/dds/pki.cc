#include "common/dds/pki.h"

#include <openssl/bio.h>
#include <openssl/bn.h>
#include <openssl/err.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/rand.h>
#include <openssl/x509.h>
#include <openssl/x509v3.h>

#include <ctime>
#include <memory>

namespace lcerl::dds::pki {
namespace {

template <auto Free>
struct Deleter {
  template <typename T>
  void operator()(T* p) const { Free(p); }
};
using Bio = std::unique_ptr<BIO, Deleter<BIO_free_all>>;
using Key = std::unique_ptr<EVP_PKEY, Deleter<EVP_PKEY_free>>;
using Cert = std::unique_ptr<X509, Deleter<X509_free>>;
using Pkcs7 = std::unique_ptr<PKCS7, Deleter<PKCS7_free>>;
using Store = std::unique_ptr<X509_STORE, Deleter<X509_STORE_free>>;
using BigNum = std::unique_ptr<BIGNUM, Deleter<BN_free>>;
using Extension = std::unique_ptr<X509_EXTENSION, Deleter<X509_EXTENSION_free>>;

// OpenSSL's newest queued reason, and the queue emptied: the next call starts clean.
std::string OpenSslReason() {
  const unsigned long code = ERR_peek_last_error();
  char text[256] = "no reason given";
  if (code != 0) ERR_error_string_n(code, text, sizeof(text));
  ERR_clear_error();
  return text;
}

Status Failed(const std::string& what) { return Status::Internal(what + ": " + OpenSslReason()); }

Bio ReadBio(const std::string& text) { return Bio(BIO_new_mem_buf(text.data(), static_cast<int>(text.size()))); }

std::string Drain(BIO* bio) {
  char* data = nullptr;
  const long size = BIO_get_mem_data(bio, &data);
  return size > 0 ? std::string(data, static_cast<size_t>(size)) : std::string();
}

StatusOr<Cert> ParseCertificate(const std::string& pem) {
  Bio bio = ReadBio(pem);
  Cert cert(PEM_read_bio_X509(bio.get(), nullptr, nullptr, nullptr));
  if (!cert) return Status::Corruption("not a PEM certificate: " + OpenSslReason());
  return cert;
}

StatusOr<Key> ParseKey(const std::string& pem) {
  Bio bio = ReadBio(pem);
  // No passphrase prompt: lcerl's keys are not encrypted, and a process must never wait on a terminal.
  const auto no_passphrase = [](char*, int, int, void*) { return 0; };
  Key key(PEM_read_bio_PrivateKey(bio.get(), nullptr, no_passphrase, nullptr));
  if (!key) return Status::Corruption("not a PEM private key: " + OpenSslReason());
  return key;
}

StatusOr<int64_t> UnixTime(const ASN1_TIME* time) {
  std::tm tm{};
  if (time == nullptr || ASN1_TIME_to_tm(time, &tm) != 1) return Status::Corruption("unreadable certificate time");
  return static_cast<int64_t>(timegm(&tm));
}

Status AddExtension(X509* cert, X509* issuer, int nid, const char* value) {
  X509V3_CTX context;
  X509V3_set_ctx_nodb(&context);
  X509V3_set_ctx(&context, issuer, cert, nullptr, nullptr, 0);
  Extension extension(X509V3_EXT_conf_nid(nullptr, &context, nid, value));
  if (!extension || X509_add_ext(cert, extension.get(), -1) != 1) return Failed("certificate extension");
  return Status::OK();
}

}  // namespace

StatusOr<std::string> NewPrivateKey() {
  Key key(EVP_EC_gen("P-256"));
  if (!key) return Failed("EC P-256 key generation");
  Bio out(BIO_new(BIO_s_mem()));
  if (PEM_write_bio_PrivateKey(out.get(), key.get(), nullptr, nullptr, 0, nullptr, nullptr) != 1)
    return Failed("writing a private key");
  return Drain(out.get());
}

StatusOr<std::string> IssueCertificate(const CertificateFields& fields, const std::string& key_pem,
                                       const std::string& issuer_certificate_pem,
                                       const std::string& issuer_key_pem) {
  auto subject_key = ParseKey(key_pem);
  if (!subject_key.ok()) return subject_key.status();
  const bool self_signed = issuer_certificate_pem.empty();
  Cert issuer;
  Key issuer_key;
  if (!self_signed) {
    auto parsed = ParseCertificate(issuer_certificate_pem);
    if (!parsed.ok()) return parsed.status();
    auto parsed_key = ParseKey(issuer_key_pem);
    if (!parsed_key.ok()) return parsed_key.status();
    issuer = std::move(*parsed);
    issuer_key = std::move(*parsed_key);
  }

  Cert cert(X509_new());
  if (!cert || X509_set_version(cert.get(), 2) != 1) return Failed("new certificate");
  unsigned char serial_bytes[16];
  if (RAND_bytes(serial_bytes, sizeof(serial_bytes)) != 1) return Failed("certificate serial number");
  serial_bytes[0] &= 0x7f;  // a positive serial
  BigNum serial(BN_bin2bn(serial_bytes, sizeof(serial_bytes), nullptr));
  if (!serial || BN_to_ASN1_INTEGER(serial.get(), X509_get_serialNumber(cert.get())) == nullptr)
    return Failed("certificate serial number");
  if (ASN1_TIME_set(X509_getm_notBefore(cert.get()), static_cast<time_t>(fields.not_before_unix)) == nullptr ||
      ASN1_TIME_set(X509_getm_notAfter(cert.get()), static_cast<time_t>(fields.not_after_unix)) == nullptr)
    return Failed("certificate validity");
  X509_NAME* name = X509_get_subject_name(cert.get());
  const auto add_entry = [name](const char* field, const std::string& value) {
    return X509_NAME_add_entry_by_txt(name, field, MBSTRING_UTF8,
                                      reinterpret_cast<const unsigned char*>(value.c_str()), -1, -1, 0) == 1;
  };
  if (!add_entry("O", fields.organization) || !add_entry("CN", fields.common_name)) return Failed("certificate name");
  X509* signer_cert = self_signed ? cert.get() : issuer.get();
  if (X509_set_issuer_name(cert.get(), X509_get_subject_name(signer_cert)) != 1 ||
      X509_set_pubkey(cert.get(), subject_key->get()) != 1)
    return Failed("certificate issuer or key");
  if (Status s = AddExtension(cert.get(), signer_cert, NID_basic_constraints,
                              fields.certificate_authority ? "critical,CA:TRUE" : "critical,CA:FALSE");
      !s.ok())
    return s;
  if (Status s = AddExtension(cert.get(), signer_cert, NID_subject_key_identifier, "hash"); !s.ok()) return s;
  EVP_PKEY* signer_key = self_signed ? subject_key->get() : issuer_key.get();
  if (X509_sign(cert.get(), signer_key, EVP_sha256()) <= 0) return Failed("signing a certificate");

  Bio out(BIO_new(BIO_s_mem()));
  if (PEM_write_bio_X509(out.get(), cert.get()) != 1) return Failed("writing a certificate");
  return Drain(out.get());
}

StatusOr<std::string> SubjectName(const std::string& certificate_pem) {
  auto cert = ParseCertificate(certificate_pem);
  if (!cert.ok()) return cert.status();
  Bio out(BIO_new(BIO_s_mem()));
  if (X509_NAME_print_ex(out.get(), X509_get_subject_name(cert->get()), 0, XN_FLAG_RFC2253) < 0)
    return Failed("certificate subject");
  return Drain(out.get());
}

StatusOr<Validity> ValidityOf(const std::string& certificate_pem) {
  auto cert = ParseCertificate(certificate_pem);
  if (!cert.ok()) return cert.status();
  auto from = UnixTime(X509_get0_notBefore(cert->get()));
  auto until = UnixTime(X509_get0_notAfter(cert->get()));
  if (!from.ok()) return from.status();
  if (!until.ok()) return until.status();
  return Validity{*from, *until};
}

Status CheckIssuedBy(const std::string& certificate_pem, const std::string& ca_pem) {
  auto cert = ParseCertificate(certificate_pem);
  if (!cert.ok()) return cert.status();
  auto ca = ParseCertificate(ca_pem);
  if (!ca.ok()) return ca.status();
  EVP_PKEY* ca_key = X509_get0_pubkey(ca->get());
  if (X509_NAME_cmp(X509_get_issuer_name(cert->get()), X509_get_subject_name(ca->get())) != 0 || ca_key == nullptr ||
      X509_verify(cert->get(), ca_key) != 1) {
    ERR_clear_error();
    return Status::Corruption("not issued by this CA");
  }
  return Status::OK();
}

Status CheckKeyMatches(const std::string& certificate_pem, const std::string& key_pem) {
  auto cert = ParseCertificate(certificate_pem);
  if (!cert.ok()) return cert.status();
  auto key = ParseKey(key_pem);
  if (!key.ok()) return key.status();
  if (X509_check_private_key(cert->get(), key->get()) != 1) {
    ERR_clear_error();
    return Status::Corruption("the private key is not the certificate's");
  }
  return Status::OK();
}

StatusOr<std::string> SignDocument(const std::string& document, const std::string& signer_certificate_pem,
                                   const std::string& signer_key_pem) {
  auto cert = ParseCertificate(signer_certificate_pem);
  if (!cert.ok()) return cert.status();
  auto key = ParseKey(signer_key_pem);
  if (!key.ok()) return key.status();
  constexpr int kFlags = PKCS7_TEXT | PKCS7_DETACHED;
  Bio content = ReadBio(document);
  Pkcs7 signature(PKCS7_sign(cert->get(), key->get(), nullptr, content.get(), kFlags));
  if (!signature) return Failed("signing a document");
  Bio again = ReadBio(document);  // the signed part is written out again beside its signature
  Bio out(BIO_new(BIO_s_mem()));
  if (SMIME_write_PKCS7(out.get(), signature.get(), again.get(), kFlags) != 1) return Failed("writing S/MIME");
  return Drain(out.get());
}

StatusOr<std::string> VerifySignedDocument(const std::string& signed_smime, const std::string& signer_certificate_pem) {
  auto signer = ParseCertificate(signer_certificate_pem);
  if (!signer.ok()) return signer.status();
  Bio in = ReadBio(signed_smime);
  BIO* detached = nullptr;
  Pkcs7 signature(SMIME_read_PKCS7(in.get(), &detached));
  Bio content(detached);
  if (!signature) return Status::Corruption("not an S/MIME signed document: " + OpenSslReason());
  struct FreeList {  // the list only: its certificate stays signer's
    void operator()(STACK_OF(X509) * list) const { sk_X509_free(list); }
  };
  std::unique_ptr<STACK_OF(X509), FreeList> signers(sk_X509_new_null());
  if (!signers || sk_X509_push(signers.get(), signer->get()) <= 0) return Failed("certificate list");
  Store store(X509_STORE_new());
  Bio out(BIO_new(BIO_s_mem()));
  if (!store || !out) return Failed("verification state");
  // NOINTERN: the signer must be the given certificate, not one the document carries; NOVERIFY: it is the trust
  // anchor itself, so there is no chain to check.
  constexpr int kFlags = PKCS7_TEXT | PKCS7_NOINTERN | PKCS7_NOVERIFY;
  if (PKCS7_verify(signature.get(), signers.get(), store.get(), content.get(), out.get(), kFlags) != 1)
    return Status::Corruption("its signature does not verify (" + OpenSslReason() +
                              "): edited after signing, or signed with another key than the permissions CA's");
  return Drain(out.get());
}

std::string UtcTimestamp(int64_t unix_seconds) {
  const time_t t = static_cast<time_t>(unix_seconds);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char text[32];
  std::strftime(text, sizeof(text), "%Y-%m-%dT%H:%M:%S", &tm);
  return text;
}

}  // namespace lcerl::dds::pki
