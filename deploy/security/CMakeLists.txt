# DDS Security keystores (`clrvis security`): the two CAs, per-node identities, permissions
# documents from the roles table, per-run grants (OpenSSL)
clrvis_library(clrvis_security
  SOURCES keystore.cc pki.cc security_documents.cc
  DEPS clrvis_core clrvis_dds OpenSSL::Crypto)
clrvis_test(keystore_test SOURCES keystore_test.cc DEPS clrvis_security clrvis_run)
