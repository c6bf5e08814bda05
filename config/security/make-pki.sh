#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# A test PKI for the DDS Security profile of the ACS bus, made with the openssl CLI
# (ECDSA P-256), and the governance and permissions documents signed into it.
#
#   config/security/make-pki.sh OUT_DIR            the CAs, governance and the three
#                                                  participants (controller, actuator, operator)
#   config/security/make-pki.sh OUT_DIR --add NAME TEMPLATE [--identity-ca DIR] [--permissions-ca DIR] [--days N]
#                                                  one more identity (tests: rogue participants);
#                                                  DIR holds ca.pem and ca_key.pem of another CA
#   config/security/make-pki.sh --ca DIR SUBJECT   a CA of its own in DIR (ca.pem, ca_key.pem)
#
# OUT_DIR afterwards (private keys mode 600; OUT_DIR belongs in a build folder, never in git):
#   identity_ca.pem  permissions_ca.pem  governance.xml  governance.p7s
#   ca/identity_ca_key.pem  ca/permissions_ca_key.pem
#   <name>/cert.pem  <name>/key.pem  <name>/permissions.xml  <name>/permissions.p7s
# A finished OUT_DIR (OUT_DIR/.complete) is left as it is, unless governance.xml or a permissions
# template is newer than it (then it is made again); delete the folder to make a new one.
# A team with its own CA replaces this script: see docs/security.md.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
days=${ACS_PKI_DAYS:-365}
org="ACS flight software"

die() { echo "make-pki: $*" >&2; exit 1; }
command -v openssl >/dev/null || die "openssl not found (apt-get install openssl)"

# new_ca DIR SUBJECT: a self-signed ECDSA P-256 CA, 10 years (openssl's default v3_ca
# extensions; a keyUsage without digitalSignature makes the S/MIME signature unverifiable).
new_ca() {
  local dir=$1 subject=$2
  mkdir -p "$dir"
  (umask 077; openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out "$dir/ca_key.pem")
  openssl req -x509 -new -key "$dir/ca_key.pem" -sha256 -days 3650 -subj "$subject" \
    -out "$dir/ca.pem"
}

# sign_doc IN OUT CA_CERT CA_KEY: S/MIME (clear text) signature, as DDS Security wants it.
sign_doc() {
  openssl smime -sign -text -in "$1" -out "$2" -signer "$3" -inkey "$4"
}

# add_identity OUT NAME TEMPLATE ID_CA_CERT ID_CA_KEY PERM_CA_CERT PERM_CA_KEY DAYS
add_identity() {
  local out=$1 name=$2 template=$3 ica=$4 icakey=$5 pca=$6 pcakey=$7 d=$8
  local dir="$out/$name"
  [ -f "$template" ] || die "$template: no such permissions template"
  mkdir -p "$dir"
  (umask 077; openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out "$dir/key.pem")
  openssl req -new -key "$dir/key.pem" -subj "/C=XX/O=$org/CN=acs-$name" -out "$dir/cert.csr"
  openssl x509 -req -in "$dir/cert.csr" -CA "$ica" -CAkey "$icakey" -CAcreateserial \
    -CAserial "$out/ca/serial" -days "$d" -sha256 -out "$dir/cert.pem" 2>/dev/null
  rm -f "$dir/cert.csr"
  # The permissions subject repeats every attribute of the certificate subject exactly.
  local subject not_before not_after
  subject=$(openssl x509 -in "$dir/cert.pem" -noout -subject -nameopt RFC2253 | sed 's/^subject=//')
  not_before=$(date -u -d '-1 day' +%Y-%m-%dT%H:%M:%S)
  not_after=$(date -u -d "+$days days" +%Y-%m-%dT%H:%M:%S)
  sed -e "s|@SUBJECT@|$subject|" -e "s|@NOT_BEFORE@|$not_before|" -e "s|@NOT_AFTER@|$not_after|" \
    "$template" >"$dir/permissions.xml"
  sign_doc "$dir/permissions.xml" "$dir/permissions.p7s" "$pca" "$pcakey"
}

if [ "${1:-}" = "--ca" ]; then
  [ $# -eq 3 ] || die "usage: make-pki.sh --ca DIR SUBJECT"
  new_ca "$2" "$3"
  exit 0
fi

[ $# -ge 1 ] || die "usage: make-pki.sh OUT_DIR [--add NAME TEMPLATE [--identity-ca DIR] [--permissions-ca DIR] [--days N]]"
out=$1
shift

if [ "${1:-}" = "--add" ]; then
  [ $# -ge 3 ] || die "usage: make-pki.sh OUT_DIR --add NAME TEMPLATE [options]"
  name=$2 template=$3
  shift 3
  [ -f "$out/.complete" ] || die "$out: make the PKI first (make-pki.sh $out)"
  ica="$out/identity_ca.pem" icakey="$out/ca/identity_ca_key.pem"
  pca="$out/permissions_ca.pem" pcakey="$out/ca/permissions_ca_key.pem"
  d=$days
  while [ $# -gt 0 ]; do
    case "$1" in
      --identity-ca) ica="$2/ca.pem"; icakey="$2/ca_key.pem"; shift 2 ;;
      --permissions-ca) pca="$2/ca.pem"; pcakey="$2/ca_key.pem"; shift 2 ;;
      --days) d=$2; shift 2 ;;
      *) die "unknown option $1" ;;
    esac
  done
  add_identity "$out" "$name" "$template" "$ica" "$icakey" "$pca" "$pcakey" "$d"
  exit 0
fi
[ $# -eq 0 ] || die "unknown argument $1"

if [ -f "$out/.complete" ]; then
  # Kept, unless a template it was made from changed since (a new topic in a permission).
  stale=$(find "$here/governance.xml" "$here/permissions" -newer "$out/.complete" -type f 2>/dev/null | head -n 1)
  [ -z "$stale" ] && exit 0
  echo "make-pki: $stale is newer than $out: making the test PKI again" >&2
fi
rm -rf "$out"
mkdir -p "$out/ca"
chmod 700 "$out/ca"
new_ca "$out/ca/identity" "/C=XX/O=$org/CN=ACS Identity CA"
new_ca "$out/ca/permissions" "/C=XX/O=$org/CN=ACS Permissions CA"
mv "$out/ca/identity/ca.pem" "$out/identity_ca.pem"
mv "$out/ca/identity/ca_key.pem" "$out/ca/identity_ca_key.pem"
mv "$out/ca/permissions/ca.pem" "$out/permissions_ca.pem"
mv "$out/ca/permissions/ca_key.pem" "$out/ca/permissions_ca_key.pem"
rmdir "$out/ca/identity" "$out/ca/permissions"

cp "$here/governance.xml" "$out/governance.xml"
sign_doc "$out/governance.xml" "$out/governance.p7s" "$out/permissions_ca.pem" "$out/ca/permissions_ca_key.pem"
for name in controller actuator operator; do
  add_identity "$out" "$name" "$here/permissions/$name.xml.in" \
    "$out/identity_ca.pem" "$out/ca/identity_ca_key.pem" \
    "$out/permissions_ca.pem" "$out/ca/permissions_ca_key.pem" "$days"
done
touch "$out/.complete"
echo "make-pki: test PKI in $out (identity CA, permissions CA, governance; controller, actuator, operator)"
