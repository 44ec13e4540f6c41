#pragma once
// The signatures and chains of a security directory, checked with OpenSSL before Fast DDS sees
// them: Fast DDS 2.9 refuses a bad file without saying which or why, a service says both.

#include <string>

#include "mwd/core/status.hpp"

namespace mwd::transport::security_check {

// cert is signed by ca_cert and valid now (kIoError with OpenSSL's reason otherwise).
core::Status verify_certificate(const std::string& cert, const std::string& ca_cert,
                                const std::string& what);

// signed_doc is S/MIME signed by ca_cert's own key, not by a certificate chaining to it
// (kIoError with OpenSSL's reason otherwise).
core::Status verify_smime(const std::string& signed_doc, const std::string& ca_cert,
                          const std::string& what);

}  // namespace mwd::transport::security_check
