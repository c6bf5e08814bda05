#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The rogue identities of the DDS Security tests, added to a test PKI made by
# config/security/make-pki.sh OUT_DIR (test only; private keys stay in the build folder):
#   intruder  real identity CA and permissions CA; may read samples, may not publish torque
#   impostor  real CAs; may publish TorqueCommand and ModeCommand: not the pinned peer
#   alien     identity from another identity CA (foreign/identity), real permissions CA
#   forger    real identity CA; permissions granting torque signed by another permissions CA
#             (foreign/permissions, with a governance of its own signed by it)
#   expired/cert.pem  the controller's subject and key, certificate already expired
# Usage: tests/security/make-rogues.sh OUT_DIR
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
pki="$here/../../config/security/make-pki.sh"
out=$1
[ -f "$out/.complete" ] || "$pki" "$out"
[ -f "$out/.rogues" ] && exit 0
"$pki" --ca "$out/foreign/identity" "/C=XX/O=Elsewhere/CN=Foreign Identity CA"
"$pki" --ca "$out/foreign/permissions" "/C=XX/O=Elsewhere/CN=Foreign Permissions CA"
openssl smime -sign -text -in "$out/governance.xml" -out "$out/foreign/governance.p7s" \
  -signer "$out/foreign/permissions/ca.pem" -inkey "$out/foreign/permissions/ca_key.pem"
"$pki" "$out" --add intruder "$here/permissions/intruder.xml.in"
"$pki" "$out" --add impostor "$here/permissions/impostor.xml.in"
"$pki" "$out" --add alien "$here/permissions/alien.xml.in" --identity-ca "$out/foreign/identity"
"$pki" "$out" --add forger "$here/permissions/forger.xml.in" --permissions-ca "$out/foreign/permissions"
mkdir -p "$out/expired"
openssl req -new -key "$out/controller/key.pem" -subj "/C=XX/O=ACS flight software/CN=acs-controller" \
  -out "$out/expired/cert.csr"
openssl x509 -req -in "$out/expired/cert.csr" -CA "$out/identity_ca.pem" -CAkey "$out/ca/identity_ca_key.pem" \
  -CAserial "$out/ca/serial" -days -1 -sha256 -out "$out/expired/cert.pem" 2>/dev/null
rm -f "$out/expired/cert.csr"
touch "$out/.rogues"
