#include "security_check.hpp"

#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>

#include <memory>

namespace mwd::transport::security_check {
namespace {

template <typename T, void (*Free)(T*)>
struct Deleter {
  void operator()(T* p) const { Free(p); }
};
using Bio = std::unique_ptr<BIO, Deleter<BIO, BIO_free_all>>;
using Cert = std::unique_ptr<X509, Deleter<X509, X509_free>>;
using Store = std::unique_ptr<X509_STORE, Deleter<X509_STORE, X509_STORE_free>>;
using StoreContext = std::unique_ptr<X509_STORE_CTX, Deleter<X509_STORE_CTX, X509_STORE_CTX_free>>;
using Pkcs7 = std::unique_ptr<PKCS7, Deleter<PKCS7, PKCS7_free>>;
void free_cert_stack(STACK_OF(X509) * stack) {
  sk_X509_free(stack);
}  // sk_X509_free is a macro
using CertStack = std::unique_ptr<STACK_OF(X509), Deleter<STACK_OF(X509), free_cert_stack>>;

std::string openssl_reason() {
  const unsigned long code = ERR_get_error();
  ERR_clear_error();
  if (code == 0) return "unknown OpenSSL error";
  char text[256];
  ERR_error_string_n(code, text, sizeof text);
  return text;
}

core::Status failed(const std::string& message) {
  return {core::StatusCode::kIoError, "security: " + message};
}

Cert read_cert(const std::string& path) {
  Bio bio(BIO_new_file(path.c_str(), "r"));
  if (!bio) return nullptr;
  return Cert(PEM_read_bio_X509(bio.get(), nullptr, nullptr, nullptr));
}

// A store holding ca_cert alone (its CA, no system roots).
core::Result<Store> store_of(const std::string& ca_cert) {
  Cert ca = read_cert(ca_cert);
  if (!ca) return failed("'" + ca_cert + "' is not a PEM certificate: " + openssl_reason());
  Store store(X509_STORE_new());
  if (!store || X509_STORE_add_cert(store.get(), ca.get()) != 1) {
    return failed("cannot load '" + ca_cert + "': " + openssl_reason());
  }
  return store;
}

}  // namespace

core::Status verify_certificate(const std::string& cert, const std::string& ca_cert,
                                const std::string& what) {
  Cert leaf = read_cert(cert);
  if (!leaf) return failed(what + " '" + cert + "' is not a PEM certificate");
  auto store = store_of(ca_cert);
  if (!store.ok()) return store.status();
  StoreContext context(X509_STORE_CTX_new());
  if (!context || X509_STORE_CTX_init(context.get(), store->get(), leaf.get(), nullptr) != 1) {
    return failed("cannot check '" + cert + "': " + openssl_reason());
  }
  if (X509_verify_cert(context.get()) != 1) {
    return failed(what + " '" + cert + "' does not verify against '" + ca_cert +
                  "': " + X509_verify_cert_error_string(X509_STORE_CTX_get_error(context.get())));
  }
  return {};
}

core::Status verify_smime(const std::string& signed_doc, const std::string& ca_cert,
                          const std::string& what) {
  Bio in(BIO_new_file(signed_doc.c_str(), "r"));
  if (!in) return failed("cannot read " + what + " '" + signed_doc + "'");
  BIO* content = nullptr;
  Pkcs7 p7(SMIME_read_PKCS7(in.get(), &content));
  Bio content_owner(content);
  if (!p7) {
    return failed(what + " '" + signed_doc +
                  "' is not an S/MIME signed document: " + openssl_reason());
  }
  // The signer must be the CA itself (PKCS7_NOINTERN: certificates inside the document are not
  // signers; PKCS7_NOVERIFY: the CA is not chained further). A document signed by a participant
  // whose certificate chains to the CA is refused: CVE-2023-24010's attack on a shared CA.
  Cert ca = read_cert(ca_cert);
  if (!ca) return failed("'" + ca_cert + "' is not a PEM certificate: " + openssl_reason());
  CertStack signers(sk_X509_new_null());
  if (!signers || sk_X509_push(signers.get(), ca.get()) == 0) {
    return failed("cannot load '" + ca_cert + "': " + openssl_reason());
  }
  Bio out(BIO_new(BIO_s_mem()));
  if (PKCS7_verify(p7.get(), signers.get(), nullptr, content, out.get(),
                   PKCS7_TEXT | PKCS7_NOINTERN | PKCS7_NOVERIFY) != 1) {
    return failed(what + " '" + signed_doc + "' is not signed by the permissions CA '" + ca_cert +
                  "': " + openssl_reason());
  }
  return {};
}

}  // namespace mwd::transport::security_check
